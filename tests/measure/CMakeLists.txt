# the agent's world model and skills against the simulator's truth: full matches
teamtune_test(measure_skills_test SOURCES skills_test.cpp LIBS teamtune_measure LABELS slow TIMEOUT 900)
