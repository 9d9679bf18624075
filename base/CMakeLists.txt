# base/: what every layer may use — owned random streams, the one shape of bad-input
# messages, the JSON field binder every file format uses, file reading and atomic
# writing, exact numbers and hashes as text, means, standard errors and medians. Depends
# on nothing of ours.
add_library(teamtune_base
  field_error.cpp
  files.cpp
  json_fields.cpp
  random.cpp
  statistics.cpp
  text.cpp)
target_include_directories(teamtune_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_base
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE teamtune_options Boost::headers)
