# The tuner: the parameterisation, the objective, NLopt with a fake executor and a
# synthetic objective on real SQLite files, CMA-ES (pagmo) on a bowl, Morris' design.
set(tuner_test_libs teamtune_tuner teamtune_db SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json)

teamtune_test(tuner_parameters_test SOURCES parameters_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_run_config_test SOURCES run_config_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_search_test SOURCES search_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_cmaes_test SOURCES cmaes_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_objective_test SOURCES objective_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_morris_test SOURCES morris_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_match_budget_test SOURCES match_budget_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_paired_tests_test SOURCES paired_tests_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_racing_test SOURCES racing_test.cpp LIBS ${tuner_test_libs})
teamtune_test(tuner_tune_race_test SOURCES tune_race_test.cpp LIBS ${tuner_test_libs})

