# The test suite: tests/<folder>/<file>_test.cpp, GoogleTest, run by ctest.
# Tests labelled "slow" (full matches, many seeds) are left out by `ctest --preset quick`.
include(GoogleTest)

# teamtune_test(<name> SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s])
function(teamtune_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main teamtune_options)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set(labels ${T_LABELS})
  if(NOT labels)
    set(labels quick)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS "${labels}" TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(base)
add_subdirectory(agent)
add_subdirectory(evaluator)
add_subdirectory(db)
add_subdirectory(docs)
add_subdirectory(reports)
add_subdirectory(serve)
add_subdirectory(simcore)
add_subdirectory(measure)
add_subdirectory(tuner)
add_subdirectory(learning)
add_subdirectory(app)
add_subdirectory(corpus)
