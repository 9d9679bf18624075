# analysis/: what stored runs say beyond their objectives (docs/ANALYSIS.md): trials'
# behaviour profiles, a sweep's response, a screen's elementary effects.
add_library(teamtune_analysis
  profile.cpp
  screen.cpp
  sweep.cpp)
target_include_directories(teamtune_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_analysis
  PUBLIC teamtune_tuner teamtune_db nlohmann_json::nlohmann_json
  PRIVATE teamtune_options)
