# serve/: teamtune serve, a read-only HTTP server of a trial database (docs/SERVE.md) on
# cpp-httplib (Debian's libcpp-httplib-dev). Its pages are the report's (reports/) plus the
# scripts of web/, compiled in like the report's assets. Only with TEAMTUNE_REPORTS=ON.
# GLOBAL: the tests of tests/serve/ are its clients
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
# zlib: the server's own gzip of what it keeps (serve/encoding.h)
find_package(ZLIB REQUIRED)

set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
add_library(teamtune_serve
  assets.cpp
  deadline_server.cpp
  encoding.cpp
  live.cpp
  reader_pool.cpp
  replays.cpp
  report_cache.cpp
  server.cpp
  stored_state.cpp)
target_include_directories(teamtune_serve PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(teamtune_serve
  PUBLIC teamtune_reports teamtune_analysis teamtune_tuner teamtune_execution teamtune_process teamtune_db nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::CPP_HTTPLIB ZLIB::ZLIB Threads::Threads teamtune_options)
set_source_files_properties(assets.cpp PROPERTIES
  COMPILE_DEFINITIONS "TEAMTUNE_SERVE_FORMAT_JS=\"${web}/format.js\";TEAMTUNE_SERVE_RUNS_JS=\"${web}/runs.js\";TEAMTUNE_SERVE_LIVE_JS=\"${web}/live.js\";TEAMTUNE_SERVE_WATCH_JS=\"${web}/watch.js\";TEAMTUNE_SERVE_CSS=\"${web}/serve.css\""
  OBJECT_DEPENDS "${web}/format.js;${web}/runs.js;${web}/live.js;${web}/watch.js;${web}/serve.css")
