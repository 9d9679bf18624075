# base/: what several layers need — owned random streams, the one shape of bad-input
# messages, the JSON field binder every file format uses, file reading and atomic
# writing, exact numbers and hashes as text, medians, the field geometry, the extended Growing
# Neural Gas (learning/ trains it, agent/ plays its policies). Depends on nothing of
# ours; every other folder may use it.
add_library(teamtune_base
  field_error.cpp
  files.cpp
  growing_neural_gas.cpp
  json_fields.cpp
  random.cpp
  statistics.cpp
  text.cpp)
target_include_directories(teamtune_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_base
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE teamtune_options Boost::headers)
