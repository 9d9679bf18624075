set(learning_libs teamtune_learning nlohmann_json::nlohmann_json)
teamtune_test(learning_reinforce_test SOURCES reinforce_test.cpp LIBS ${learning_libs})
teamtune_test(learning_approach_task_test SOURCES approach_task_test.cpp LIBS ${learning_libs})
# the kick task: episodes of the agent's kick_to in the match simulator
teamtune_test(learning_kick_task_test SOURCES kick_task_test.cpp LIBS ${learning_libs})
# its evaluation: the four rows, hand-coded and learned, the floors
teamtune_test(learning_kick_evaluation_test SOURCES kick_evaluation_test.cpp LIBS ${learning_libs})
# learning kick_to's approach on it
teamtune_test(learning_kick_learning_test SOURCES kick_learning_test.cpp LIBS ${learning_libs})
teamtune_test(learning_determinism_test SOURCES determinism_test.cpp LIBS ${learning_libs})
# trains 2 x 10 000 episodes: the result docs/LEARNING.md records
teamtune_test(learning_training_test SOURCES training_test.cpp LIBS ${learning_libs} LABELS slow TIMEOUT 900)
# learning runs stored in real database files
teamtune_test(learning_run_test SOURCES learning_run_test.cpp LIBS ${learning_libs} teamtune_db)
