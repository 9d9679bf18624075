# The execution layer: the dispatcher's books, the worker protocol against the in-process
# match, and the worker pool with real processes (and one that misbehaves on request).
set(execution_test_libs teamtune_tuner teamtune_db SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json)

teamtune_test(execution_dispatch_test SOURCES dispatch_test.cpp LIBS ${execution_test_libs})
teamtune_test(execution_worker_protocol_test SOURCES worker_protocol_test.cpp LIBS ${execution_test_libs})

# A worker that misbehaves on request (crash, hang, error) for the pool's failure tests.
add_executable(execution_fault_worker fault_worker.cpp)
target_include_directories(execution_fault_worker PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(execution_fault_worker PRIVATE teamtune_execution teamtune_options)

teamtune_test(execution_worker_pool_test SOURCES worker_pool_test.cpp LIBS ${execution_test_libs} TIMEOUT 180)
target_compile_definitions(execution_worker_pool_test PRIVATE
  TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>" TEAMTUNE_FAULT_WORKER="$<TARGET_FILE:execution_fault_worker>")
add_dependencies(execution_worker_pool_test teamtune execution_fault_worker)
