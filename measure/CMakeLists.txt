# measure/: measurements made on matches from outside the agents — the oracle of the
# coordination metric, the skills lab (the agent's world model and skills against the
# simulator's truth) — and the match as every tool plays it, with its record.
add_library(teamtune_measure
  match_record.cpp
  oracle.cpp
  play_match.cpp
  skills_lab.cpp)
target_include_directories(teamtune_measure PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_measure
  PUBLIC teamtune_simcore teamtune_agent teamtune_evaluator nlohmann_json::nlohmann_json
  PRIVATE teamtune_options)
