# The tuner: the parameterisation, the objective, NLopt with a fake executor and a
# synthetic objective on real SQLite files, CMA-ES (pagmo) on a bowl, and the worker pool
# with real processes.
set(tuner_test_libs teamtune_tuner teamtune_db SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json)

teamtune_test(tuner_parameters_test SOURCES parameters_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_run_config_test SOURCES run_config_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_search_test SOURCES search_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_cmaes_test SOURCES cmaes_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_objective_test SOURCES objective_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_screen_test SOURCES screen_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_race_test SOURCES race_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_tune_race_test SOURCES tune_race_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_progress_test SOURCES progress_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_dispatch_test SOURCES dispatch_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_worker_protocol_test SOURCES worker_protocol_test.cpp LIBS ${tuner_test_libs})

# A worker that misbehaves on request (crash, hang, error) for the pool's failure tests.
add_executable(tuner_fault_worker fault_worker.cpp)
target_include_directories(tuner_fault_worker PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tuner_fault_worker PRIVATE teamtune_tuner teamtune_options)

teamtune_test(tuner_worker_pool_test SOURCES worker_pool_test.cpp LIBS ${tuner_test_libs} TIMEOUT 180)
target_compile_definitions(tuner_worker_pool_test PRIVATE
  TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>" TEAMTUNE_FAULT_WORKER="$<TARGET_FILE:tuner_fault_worker>")
add_dependencies(tuner_worker_pool_test teamtune tuner_fault_worker)
