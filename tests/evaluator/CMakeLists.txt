teamtune_test(evaluator_test SOURCES situation_test.cpp goal_functions_test.cpp decide_test.cpp weights_test.cpp
              LIBS teamtune_evaluator nlohmann_json::nlohmann_json)
