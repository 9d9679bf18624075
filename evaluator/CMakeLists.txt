# The default weights are data; they are compiled in so the team `mrb` needs no files.
set(default_weights ${CMAKE_CURRENT_SOURCE_DIR}/data/default_weights.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${default_weights})
file(READ ${default_weights} DEFAULT_WEIGHTS_JSON)
configure_file(default_weights_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_weights_data.cpp @ONLY)

add_library(teamtune_evaluator
  evaluator.cpp
  formation.cpp
  goal_functions.cpp
  prediction.cpp
  situation.cpp
  team_action.cpp
  weights.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/default_weights_data.cpp)
target_include_directories(teamtune_evaluator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_evaluator
  PUBLIC teamtune_base teamtune_pitch Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE teamtune_options)
