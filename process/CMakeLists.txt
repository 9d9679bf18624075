# process/: what a long-running command needs from the process it runs in: the stop
# signals, the progress line on a terminal, durations on the command line, the build's
# git commit and the trial database's writer lock.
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

add_library(teamtune_process
  database_lock.cpp
  duration.cpp
  progress.cpp
  signals.cpp
  ${git_commit_cpp})
add_dependencies(teamtune_process teamtune_git_commit)
target_include_directories(teamtune_process PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_process PRIVATE teamtune_options)
