# The trial database: schema and migrations, the one writer, the readers (docs/SCHEMA.md).
# The only folder that includes SQLite; its public headers (records.h, writer.h,
# reader.h) use std types only.
add_library(teamtune_db
  connection.cpp
  reader.cpp
  records.cpp
  schema.cpp
  writer.cpp)
target_include_directories(teamtune_db PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_db
  PUBLIC teamtune_base
  PRIVATE teamtune_options SQLiteCpp SQLite::SQLite3 nlohmann_json::nlohmann_json PkgConfig::XXHASH)
