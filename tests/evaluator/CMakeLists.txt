teamtune_test(evaluator_test SOURCES situation_test.cpp goal_functions_test.cpp decide_test.cpp weights_test.cpp
              LIBS teamtune_evaluator nlohmann_json::nlohmann_json)
teamtune_test(evaluator_weights_matter_test SOURCES weights_matter_test.cpp LIBS teamtune_simcore teamtune_agent
              LABELS slow TIMEOUT 900)
