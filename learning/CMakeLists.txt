# The approach skill (docs/LEARNING.md): the task, ReinforceGng, the hand-coded baseline,
# the policy file, the pictures, and learning runs stored through db/ (learning_run.cpp);
# the kick task in the match simulator, whose measured starts are compiled in.
set(kick_starts ${CMAKE_CURRENT_SOURCE_DIR}/data/kick_starts.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${kick_starts})
file(READ ${kick_starts} KICK_STARTS_JSON)
configure_file(kick_starts_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/kick_starts_data.cpp @ONLY)

add_library(teamtune_learning
  approach_learning.cpp
  approach_task.cpp
  hand_coded_controller.cpp
  kick_evaluation.cpp
  kick_learning.cpp
  kick_task.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/kick_starts_data.cpp
  learning_run.cpp
  plot.cpp
  policy_file.cpp
  reinforce_gng.cpp)
target_include_directories(teamtune_learning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_learning
  PUBLIC teamtune_base teamtune_gng teamtune_agent Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE teamtune_measure teamtune_db teamtune_options PkgConfig::CAIRO)
