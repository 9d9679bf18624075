# The approach skill (docs/LEARNING.md): the task, ReinforceGng, the hand-coded baseline,
# the policy file, the pictures, and learning runs stored through db/ (learning_run.cpp).
add_library(teamtune_learning
  approach_learning.cpp
  approach_task.cpp
  growing_neural_gas.cpp
  hand_coded_controller.cpp
  learning_run.cpp
  plot.cpp
  policy_file.cpp
  reinforce_gng.cpp)
target_include_directories(teamtune_learning PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_learning
  PUBLIC teamtune_base Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE teamtune_db teamtune_options PkgConfig::CAIRO)
