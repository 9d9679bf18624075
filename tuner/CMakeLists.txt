# The tuner (docs/TUNING.md): NLopt or CMA-ES (pagmo) search over per-situation weights,
# sweeps and screens, the match objective, racing, resume by replay, validation; the
# search benchmark's executor of a known noisy function. The only folder that includes
# <nlopt.hpp> or pagmo.
add_library(teamtune_tuner
  function_executor.cpp
  match_plan.cpp
  morris.cpp
  objective.cpp
  paired_tests.cpp
  parameters.cpp
  racing.cpp
  run_config.cpp
  run_config_format.cpp
  run_race.cpp
  search.cpp
  search_cmaes.cpp
  stored_run.cpp
  sweep_axes.cpp
  terms.cpp
  tuner.cpp
  validation.cpp)
target_include_directories(teamtune_tuner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_tuner
  PUBLIC teamtune_execution teamtune_process teamtune_simcore teamtune_measure teamtune_db nlohmann_json::nlohmann_json
  PRIVATE teamtune_options PkgConfig::NLOPT_CXX Pagmo::pagmo)
