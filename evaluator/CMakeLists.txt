add_library(teamtune_evaluator INTERFACE)
target_include_directories(teamtune_evaluator INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_evaluator INTERFACE Eigen3::Eigen)
