# The tuner (docs/TUNING.md): NLopt or CMA-ES (pagmo) search over per-situation weights,
# the match objective, match executors (worker processes), resume by replay, validation.
# The only folder that includes <nlopt.hpp>, pagmo or <mpi.h>.
#
# The commit the binary is built from is stored with every run (runs.git_commit); it is
# read at build time (not configure time) so it follows new commits without a re-run of
# CMake. Only `git rev-parse` runs: it never takes the index lock other git users share.
set(git_commit_cpp ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cpp)
add_custom_target(teamtune_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${git_commit_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake
  BYPRODUCTS ${git_commit_cpp}
  COMMENT "Reading the git commit"
  VERBATIM)

add_library(teamtune_tuner
  database_lock.cpp
  dispatch.cpp
  duration.cpp
  function_executor.cpp
  match_executor.cpp
  mpi_executor.cpp
  objective.cpp
  parameters.cpp
  profile.cpp
  progress.cpp
  race.cpp
  racing.cpp
  run_config.cpp
  screen.cpp
  search.cpp
  search_cmaes.cpp
  signals.cpp
  sweep.cpp
  terms.cpp
  tuner.cpp
  validation.cpp
  worker.cpp
  worker_pool.cpp
  ${git_commit_cpp})
add_dependencies(teamtune_tuner teamtune_git_commit)
target_include_directories(teamtune_tuner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_tuner
  PUBLIC teamtune_simcore teamtune_measure teamtune_db nlohmann_json::nlohmann_json
  PRIVATE teamtune_options PkgConfig::NLOPT_CXX Pagmo::pagmo MPI::MPI_CXX)
