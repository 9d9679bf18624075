add_library(teamtune_agent
  field.cpp
  team.cpp
  builtin/chaser.cpp
  builtin/idle.cpp)
target_include_directories(teamtune_agent PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_agent PUBLIC Eigen3::Eigen PRIVATE teamtune_options)
