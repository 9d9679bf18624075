# libFuzzer targets, one per parser of outside input (docs/RELIABILITY.md, "Fuzzing").
# Built only by the fuzz preset (clang, TEAMTUNE_FUZZ=ON), which compiles every library
# with -fsanitize=fuzzer-no-link,address,undefined; ./dev.sh fuzz runs them.
add_custom_target(fuzz_targets)  # all of them, without the rest of the project
function(teamtune_fuzz name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  add_dependencies(fuzz_targets ${name}_fuzz)
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN} teamtune_options)
  target_include_directories(${name}_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endfunction()

teamtune_fuzz(match_config teamtune_simcore)
teamtune_fuzz(weights teamtune_evaluator)
teamtune_fuzz(run_config teamtune_tuner)
teamtune_fuzz(approach_policy teamtune_learning)
teamtune_fuzz(worker_line teamtune_tuner)
teamtune_fuzz(flags teamtune_app_commands teamtune_tuner)
if(TEAMTUNE_REPORTS)
  teamtune_fuzz(match_record teamtune_reports)
endif()
