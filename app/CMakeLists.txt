add_library(teamtune_app_commands STATIC
  bench_command.cpp
  commands.cpp
  learn_command.cpp
  match_command.cpp
  options.cpp
  replay_command.cpp
  report_command.cpp
  runs_command.cpp
  serve_command.cpp
  shots_command.cpp
  skills_command.cpp
  tabular.cpp
  trials_command.cpp
  best_command.cpp
  reproduce_command.cpp
  screen_command.cpp
  sweep_command.cpp
  tune_command.cpp
  tuner_support.cpp
  validate_command.cpp
  worker_command.cpp)
target_include_directories(teamtune_app_commands PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_app_commands
  PUBLIC teamtune_simcore teamtune_measure teamtune_agent teamtune_learning teamtune_db teamtune_tuner teamtune_analysis CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE teamtune_options)
# Without reports/ (TEAMTUNE_REPORTS=OFF) report, replay and match --replay refuse to run
# (reports/support.h). Only this target sees the definition, so toggling the option
# recompiles app/ and leaves every library's objects (and their ccache entries) alone.
if(TEAMTUNE_REPORTS)
  target_sources(teamtune_app_commands PRIVATE report_settings.cpp)
  target_link_libraries(teamtune_app_commands PUBLIC teamtune_reports teamtune_serve)
endif()
target_compile_definitions(teamtune_app_commands PRIVATE TEAMTUNE_REPORTS=$<BOOL:${TEAMTUNE_REPORTS}>)

add_executable(teamtune main.cpp)
target_link_libraries(teamtune PRIVATE teamtune_app_commands teamtune_options)
