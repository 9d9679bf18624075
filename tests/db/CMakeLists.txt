# The trial database: real SQLite files in temporary directories, real processes, no mocks.
set(db_test_libs teamtune_db SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json)

# The writer and reader processes of the concurrency and crash tests; the fixture maker.
add_executable(db_test_helper db_test_helper.cpp)
target_include_directories(db_test_helper PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(db_test_helper PRIVATE teamtune_db teamtune_options)

teamtune_test(db_open_test SOURCES open_test.cpp LIBS ${db_test_libs})
teamtune_test(db_writer_test SOURCES writer_test.cpp LIBS ${db_test_libs})
teamtune_test(db_reader_test SOURCES reader_test.cpp LIBS ${db_test_libs})
teamtune_test(db_two_connections_test SOURCES two_connections_test.cpp LIBS ${db_test_libs})
# The upgrade of a file of schema version 1, made by the test with version 1's SQL only.
teamtune_test(db_migration_test SOURCES migration_test.cpp LIBS ${db_test_libs})

# Real processes: the helper as writer and reader, killed with SIGKILL.
teamtune_test(db_concurrency_test SOURCES concurrency_test.cpp LIBS ${db_test_libs} LABELS slow TIMEOUT 120)
teamtune_test(db_crash_test SOURCES crash_test.cpp LIBS ${db_test_libs} LABELS slow TIMEOUT 120)
foreach(test db_concurrency_test db_crash_test)
  target_compile_definitions(${test} PRIVATE TEAMTUNE_DB_HELPER="$<TARGET_FILE:db_test_helper>")
  add_dependencies(${test} db_test_helper)
endforeach()

# Python as a real client: every query of docs/SCHEMA.md, as printed there, through the
# sqlite3 shell and Debian's python3-pandas (importable from Debian's /usr/bin/python3
# only, not from a pyenv or venv python) against a database the helper produces.
set(schema_fixture ${CMAKE_CURRENT_BINARY_DIR}/schema_examples.db)
add_test(NAME db_schema_fixture COMMAND db_test_helper fixture ${schema_fixture})
set_tests_properties(db_schema_fixture PROPERTIES FIXTURES_SETUP db_schema_database LABELS quick)
add_test(NAME db_schema_examples
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/schema_examples_test.py
          ${PROJECT_SOURCE_DIR}/docs/SCHEMA.md ${schema_fixture})
set_tests_properties(db_schema_examples PROPERTIES FIXTURES_REQUIRED db_schema_database LABELS quick TIMEOUT 120)
