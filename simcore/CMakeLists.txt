add_library(teamtune_simcore
  field.cpp
  match.cpp
  match_config.cpp
  match_record.cpp
  match_result.cpp
  physics_floor.cpp
  physics_ode.cpp
  referee.cpp
  state_hash.cpp
  vision.cpp)
target_include_directories(teamtune_simcore PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_simcore
  PUBLIC teamtune_base teamtune_agent Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE teamtune_options PkgConfig::ODE PkgConfig::XXHASH)
