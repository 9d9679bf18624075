# gng/: the extended Growing Neural Gas, the function approximator of the learned policies:
# agent/ plays a trained one (the learned kick), learning/ trains them; and its stored form.
add_library(teamtune_gng growing_neural_gas.cpp stored_network.cpp)
target_include_directories(teamtune_gng PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_gng
  PUBLIC teamtune_base Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE teamtune_options)
