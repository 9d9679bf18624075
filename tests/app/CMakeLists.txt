# Command-line tests run the real binary.
teamtune_test(app_match_command_test SOURCES match_command_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(app_match_command_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>"
  TEAMTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(app_match_command_test teamtune)

teamtune_test(app_db_commands_test SOURCES db_commands_test.cpp LIBS teamtune_db nlohmann_json::nlohmann_json)
target_compile_definitions(app_db_commands_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
add_dependencies(app_db_commands_test teamtune)

# trials --trial's behaviour profile on a real tuning run
teamtune_test(app_profile_command_test SOURCES profile_command_test.cpp
  LIBS teamtune_db SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json)
target_compile_definitions(app_profile_command_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>"
  TEAMTUNE_WITH_REPORTS=$<BOOL:${TEAMTUNE_REPORTS}>)
add_dependencies(app_profile_command_test teamtune)

# teamtune sweep: grids, workers, SIGKILL and resume, the report's sweep, bad input
teamtune_test(app_sweep_command_test SOURCES sweep_command_test.cpp
  LIBS teamtune_db teamtune_evaluator nlohmann_json::nlohmann_json TIMEOUT 300)
target_compile_definitions(app_sweep_command_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>"
  TEAMTUNE_WITH_REPORTS=$<BOOL:${TEAMTUNE_REPORTS}>)
add_dependencies(app_sweep_command_test teamtune)

# teamtune screen: the design's points, workers, SIGKILL and resume, --results, bad input
teamtune_test(app_screen_command_test SOURCES screen_command_test.cpp
  LIBS teamtune_db nlohmann_json::nlohmann_json LABELS slow TIMEOUT 300)
target_compile_definitions(app_screen_command_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
add_dependencies(app_screen_command_test teamtune)

teamtune_test(app_learn_command_test SOURCES learn_command_test.cpp LIBS teamtune_db nlohmann_json::nlohmann_json)
target_compile_definitions(app_learn_command_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
add_dependencies(app_learn_command_test teamtune)

# The tuner's commands on small runs of the real binary: errors and the stored-run
# commands (quick), and tune itself killed, interrupted and resumed (slow).
teamtune_test(app_tuner_commands_test SOURCES tuner_commands_test.cpp
  LIBS teamtune_db SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json TIMEOUT 120)
teamtune_test(app_tune_command_test SOURCES tune_command_test.cpp
  LIBS teamtune_db nlohmann_json::nlohmann_json LABELS slow TIMEOUT 300)
foreach(test app_tuner_commands_test app_tune_command_test)
  target_compile_definitions(${test} PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
  add_dependencies(${test} teamtune)
endforeach()

# The tuner's commands as an MPI job under the real mpirun, on loopback (docs/CLUSTER.md).
# mpi_other_build is a rank of another build (another fingerprint), which the job refuses;
# mpi_silent_player a rank that takes a match and never answers.
add_executable(mpi_other_build mpi_other_build.cpp)
target_link_libraries(mpi_other_build PRIVATE teamtune_tuner teamtune_options)
add_executable(mpi_silent_player mpi_silent_player.cpp)
target_link_libraries(mpi_silent_player PRIVATE teamtune_tuner teamtune_options)
teamtune_test(app_mpi_test SOURCES mpi_test.cpp LIBS teamtune_db nlohmann_json::nlohmann_json LABELS slow TIMEOUT 600)
target_compile_definitions(app_mpi_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>" MPIRUN="${MPIEXEC_EXECUTABLE}"
  OTHER_BUILD="$<TARGET_FILE:mpi_other_build>" SILENT_PLAYER="$<TARGET_FILE:mpi_silent_player>"
  SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(app_mpi_test teamtune mpi_other_build mpi_silent_player)

# What a hostile but realistic user tries (docs/RELIABILITY.md, cases 12-21): outputs at
# devices, FIFOs and links, outputs that are inputs, extreme learning options, huge
# counts, a database link, a full disk (a tmpfs, as root), a trial without its weights
teamtune_test(app_outputs_and_bounds_test SOURCES outputs_and_bounds_test.cpp
  LIBS SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json TIMEOUT 300)
target_compile_definitions(app_outputs_and_bounds_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
add_dependencies(app_outputs_and_bounds_test teamtune)
