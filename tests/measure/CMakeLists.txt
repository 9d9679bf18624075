# the agent's world model and skills against the simulator's truth: full matches
teamtune_test(measure_skills_test SOURCES skills_test.cpp LIBS teamtune_measure LABELS slow TIMEOUT 900)
# the shot-quality model: its fit, its calibration table, and a short real match's attempts
teamtune_test(measure_shot_quality_test SOURCES shot_quality_test.cpp LIBS teamtune_measure)
# the behaviour profile of a match's statistics, counted again from its match record
teamtune_test(measure_profile_test SOURCES profile_test.cpp LIBS teamtune_measure)
# the skills' targets against the table of docs/AGENT.md that quotes them
teamtune_test(measure_skill_targets_test SOURCES skill_targets_test.cpp LIBS teamtune_measure)
target_compile_definitions(measure_skill_targets_test PRIVATE TEAMTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# the shot-quality model's fit: pairing plan, chunked play, log loss, held-out calibration
teamtune_test(measure_shot_fit_test SOURCES shot_fit_test.cpp LIBS teamtune_measure)
# the speed figures of teamtune bench, on short matches
teamtune_test(measure_speed_test SOURCES speed_test.cpp LIBS teamtune_measure)
