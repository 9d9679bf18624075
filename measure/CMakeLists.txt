# measure/: measurements made on matches from outside the agents — the oracle of the
# coordination metric, the skills lab (the agent's world model and skills against the
# simulator's truth), the shot-quality model and its fit — and the match as every tool
# plays it, with its record.
# The shot-quality model's coefficients are data (fitted by `teamtune shots fit`);
# they are compiled in so expected goals need no files.
set(shot_quality ${CMAKE_CURRENT_SOURCE_DIR}/data/shot_quality.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${shot_quality})
file(READ ${shot_quality} SHOT_QUALITY_JSON)
configure_file(shot_quality_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shot_quality_data.cpp @ONLY)

add_library(teamtune_measure
  match_record.cpp
  oracle.cpp
  play_match.cpp
  shot_fit.cpp
  shot_quality.cpp
  skills_lab.cpp
  speed.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/shot_quality_data.cpp)
target_include_directories(teamtune_measure PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_measure
  PUBLIC teamtune_simcore teamtune_agent teamtune_evaluator teamtune_base nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE teamtune_options)
