# The trial database: real SQLite files in temporary directories, real processes, no mocks.
set(db_test_libs teamtune_db SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json)

# The writer and reader processes of the concurrency and crash tests; the fixture maker.
add_executable(db_test_helper db_test_helper.cpp)
target_include_directories(db_test_helper PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(db_test_helper PRIVATE teamtune_db teamtune_options)

teamtune_test(db_open_test SOURCES open_test.cpp LIBS ${db_test_libs})
