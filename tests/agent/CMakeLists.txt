teamtune_test(agent_world_model_test SOURCES world_model_test.cpp LIBS teamtune_agent)
teamtune_test(agent_simple_test SOURCES simple_test.cpp LIBS teamtune_simcore teamtune_agent LABELS slow TIMEOUT 900)
