# The kick calibration table and the learned kick policy (the team mrb-learned's) are
# data; they are compiled in so the agent needs no files.
set(kick_calibration ${CMAKE_CURRENT_SOURCE_DIR}/data/kick_calibration.json)
set(kick_policy ${CMAKE_CURRENT_SOURCE_DIR}/data/kick_policy.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${kick_calibration} ${kick_policy})
file(READ ${kick_calibration} KICK_CALIBRATION_JSON)
file(READ ${kick_policy} KICK_POLICY_JSON)
configure_file(kick_calibration_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/kick_calibration_data.cpp @ONLY)
configure_file(kick_policy_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/kick_policy_data.cpp @ONLY)

add_library(teamtune_agent
  decision_names.cpp
  executor.cpp
  field.cpp
  kick_approach.cpp
  kick_model.cpp
  kick_policy.cpp
  player_agent.cpp
  situation_input.cpp
  skills.cpp
  team.cpp
  world_model.cpp
  teams/chaser.cpp
  teams/idle.cpp
  teams/mrb.cpp
  teams/simple.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/kick_calibration_data.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/kick_policy_data.cpp)
target_include_directories(teamtune_agent PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_agent
  PUBLIC teamtune_evaluator teamtune_gng teamtune_pitch Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE teamtune_options)
