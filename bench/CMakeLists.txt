# One agent cycle on recorded percepts (issue: the complete agent).
add_executable(agent_bench agent_bench.cpp)
target_link_libraries(agent_bench PRIVATE teamtune_simcore teamtune_agent benchmark::benchmark teamtune_options)

# The trial database: commit one trial of 32 matches; `teamtune trials --top 10` on
# 10 000 trials x 32 matches, end to end (docs/PERFORMANCE.md, "Trial database").
add_executable(db_bench db_bench.cpp)
target_include_directories(db_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(db_bench PRIVATE teamtune_db benchmark::benchmark teamtune_options)
target_compile_definitions(db_bench PRIVATE
  TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>"
  TEAMTUNE_BENCH_FIXTURE="${CMAKE_CURRENT_BINARY_DIR}/trials-10000x32.db")
add_dependencies(db_bench teamtune)

# learning/: 10 000 training episodes (target <= 60 s on one core), one learning step,
# 1 000 held-out episodes (docs/PERFORMANCE.md, "Learning").
add_executable(learning_bench learning_bench.cpp)
target_link_libraries(learning_bench PRIVATE teamtune_learning benchmark::benchmark teamtune_options)
# One full decision of the decision layer on recorded world situations.
add_executable(decision_bench decision_bench.cpp)
target_link_libraries(decision_bench PRIVATE teamtune_simcore teamtune_agent teamtune_evaluator benchmark::benchmark teamtune_options)

# The tuner: its overhead per trial against match time on one worker (target <= 1 %) and
# matches/s on 1 and 2 worker processes (target >= 1.8x) (docs/PERFORMANCE.md, "Tuner").
add_executable(tuner_bench tuner_bench.cpp)
target_include_directories(tuner_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tuner_bench PRIVATE teamtune_tuner teamtune_db nlohmann_json::nlohmann_json teamtune_options)
target_compile_definitions(tuner_bench PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
add_dependencies(tuner_bench teamtune)

# Search strategies on a noisy test function with a known optimum, through the real
# coordinator and trial database (docs/TUNING.md, "The search benchmark").
add_executable(search_bench search_bench.cpp)
target_include_directories(search_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(search_bench PRIVATE teamtune_tuner teamtune_db nlohmann_json::nlohmann_json teamtune_options)

# The cluster executor as an MPI job: dispatch rate through MPI with matches that cost
# nothing (target >= 5 000 tasks/s), and 3 ranks against 2 local workers (target >= 0.95x)
# (docs/PERFORMANCE.md, "MPI").
add_executable(mpi_bench mpi_bench.cpp)
target_include_directories(mpi_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mpi_bench PRIVATE teamtune_tuner teamtune_measure nlohmann_json::nlohmann_json teamtune_options)
target_compile_definitions(mpi_bench PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
add_dependencies(mpi_bench teamtune)

# A kick policy file played against the default team on held-out full matches (the
# policies `teamtune learn kick` writes besides the compiled-in one; docs/LEARNING.md,
# "The learned kick in matches").
add_executable(kick_policy_matches kick_policy_matches.cpp)
target_link_libraries(kick_policy_matches PRIVATE teamtune_simcore teamtune_agent teamtune_options)
