teamtune_test(agent_world_model_test SOURCES world_model_test.cpp LIBS teamtune_agent)
teamtune_test(agent_skills_test SOURCES skills_test.cpp LIBS teamtune_app_commands LABELS slow TIMEOUT 900)
teamtune_test(agent_simple_team_test SOURCES simple_team_test.cpp LIBS teamtune_simcore teamtune_agent LABELS slow TIMEOUT 900)
