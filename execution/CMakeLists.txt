# execution/: how matches get played for the tuner, the dashboard and the shot model's
# fit: match tasks and their outcomes, the executor in this process, the pool of worker
# processes and its protocol, the dispatcher both transports share, and the MPI ranks.
# The only folder that includes <mpi.h>.
add_library(teamtune_execution
  dispatch.cpp
  match_executor.cpp
  mpi_executor.cpp
  worker.cpp
  worker_pool.cpp)
target_include_directories(teamtune_execution PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_execution
  PUBLIC teamtune_simcore teamtune_measure teamtune_agent nlohmann_json::nlohmann_json
  PRIVATE teamtune_process teamtune_options MPI::MPI_CXX)
