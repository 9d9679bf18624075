# serve/: the live figures, its gzip, and the real server on loopback (httplib's client) answering
# the report's fixture database while a writer adds to it. Only with reports/.
if(NOT TEAMTUNE_REPORTS)
  return()
endif()
find_package(ZLIB REQUIRED)
teamtune_test(serve_test SOURCES serve_test.cpp
  LIBS teamtune_serve teamtune_tuner teamtune_db teamtune_evaluator PkgConfig::CPP_HTTPLIB ZLIB::ZLIB
       nlohmann_json::nlohmann_json
  TIMEOUT 120)
# the server's own gzip, read back by zlib's decompressor
teamtune_test(serve_encoding_test SOURCES encoding_test.cpp LIBS teamtune_serve ZLIB::ZLIB)
# replays are played by the real worker, or by a worker that hangs or fails on a seed
target_compile_definitions(serve_test PRIVATE
  TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>" TEAMTUNE_FAULT_WORKER="$<TARGET_FILE:execution_fault_worker>")
add_dependencies(serve_test teamtune execution_fault_worker)

# the real binary: its address line, the warning off loopback, bad input
teamtune_test(serve_command_test SOURCES serve_command_test.cpp
  LIBS teamtune_tuner teamtune_db teamtune_evaluator PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json TIMEOUT 120)
target_compile_definitions(serve_command_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
add_dependencies(serve_command_test teamtune)

# In headless Chromium against a real tune writing trials, and watching a stored match
# (docs/SERVE.md): labelled "slow" and "browser" like the report's browser tests. Screenshots go to test-artifacts/serve/.
find_program(TEAMTUNE_NODE node)
if(TEAMTUNE_NODE)
  foreach(name live watch)
    add_test(NAME serve_browser_${name}
      COMMAND ${TEAMTUNE_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/${name}.test.mjs
        --teamtune $<TARGET_FILE:teamtune>
        --work ${CMAKE_CURRENT_BINARY_DIR}/browser-work
        --artifacts ${PROJECT_BINARY_DIR}/test-artifacts/serve)
    set_tests_properties(serve_browser_${name} PROPERTIES LABELS "slow;browser" TIMEOUT 240)
  endforeach()
endif()
