# pitch/: the pitch's geometry as the players know it, the figures every layer from the
# decision layer down to the simulator reasons with. Header only.
add_library(teamtune_pitch INTERFACE)
target_include_directories(teamtune_pitch INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_pitch INTERFACE Eigen3::Eigen)
