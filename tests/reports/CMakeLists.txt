# reports/: unit tests, and browser tests of the report and the replay viewer in headless
# Chromium (Debian's chromium, driven by playwright-core from node_modules).

# A build without reports/ (TEAMTUNE_REPORTS=OFF) registers none of them: each needs the
# library or the page. It checks instead that the binary says so and that the match record,
# which simcore writes, works without it.
if(NOT TEAMTUNE_REPORTS)
  teamtune_test(reports_unavailable_test SOURCES unavailable_test.cpp LIBS nlohmann_json::nlohmann_json)
  target_compile_definitions(reports_unavailable_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>")
  add_dependencies(reports_unavailable_test teamtune)
  return()
endif()

# the fixture databases store real run configs (tuner::RunConfig::to_json)
set(reports_test_libs teamtune_reports teamtune_tuner teamtune_db teamtune_evaluator nlohmann_json::nlohmann_json)

# the fixture databases of the browser tests and of bench/report_bench.mjs
add_executable(report_fixture report_fixture.cpp)
target_include_directories(report_fixture PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(report_fixture PRIVATE ${reports_test_libs} teamtune_options)

teamtune_test(reports_test SOURCES reports_test.cpp LIBS ${reports_test_libs})
target_compile_definitions(reports_test PRIVATE TEAMTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# teamtune report, replay and match --replay: the real binary, bad input included
teamtune_test(reports_commands_test SOURCES commands_test.cpp LIBS ${reports_test_libs})
target_compile_definitions(reports_commands_test PRIVATE TEAMTUNE_BINARY="$<TARGET_FILE:teamtune>"
  TEAMTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(reports_commands_test teamtune)

# Browser tests: labelled "slow" (a Chromium start and real matches: ~15 s each, left out by
# ./dev.sh test --quick) and "browser" (ctest -LE browser leaves them out where Chromium
# cannot be installed; ./dev.sh installs it). Screenshots go to test-artifacts/reports/.
find_program(TEAMTUNE_NODE node)
if(TEAMTUNE_NODE)
  set(browser_dir ${CMAKE_CURRENT_SOURCE_DIR}/browser)
  set(browser_args
    --teamtune $<TARGET_FILE:teamtune>
    --fixture $<TARGET_FILE:report_fixture>
    --work ${CMAKE_CURRENT_BINARY_DIR}/browser-work
    --artifacts ${PROJECT_BINARY_DIR}/test-artifacts/reports)
  foreach(page report replay analysis)
    add_test(NAME reports_browser_${page}
      COMMAND ${TEAMTUNE_NODE} ${browser_dir}/${page}.test.mjs ${browser_args})
    set_tests_properties(reports_browser_${page} PROPERTIES LABELS "slow;browser" TIMEOUT 240)
  endforeach()
  add_dependencies(report_fixture teamtune)
else()
  message(WARNING "node not found: the browser tests of reports/ are not registered (./dev.sh installs nodejs)")
endif()
