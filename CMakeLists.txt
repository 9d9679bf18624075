cmake_minimum_required(VERSION 3.25)
project(teamtune VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TEAMTUNE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The release preset (what dev.sh and CI build) turns warnings into errors, so that a new
# warning fails CI instead of scrolling past; other compilers than Debian's may warn of
# other things, so it is off by default.
option(TEAMTUNE_WERROR "Treat compiler warnings as errors" OFF)
# The fuzz preset: clang, every library instrumented for libFuzzer (and ASan + UBSan), and
# the fuzz targets of tests/fuzz/ (docs/RELIABILITY.md, "Fuzzing").
option(TEAMTUNE_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(TEAMTUNE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TEAMTUNE_BUILD_BENCH "Build the Google Benchmark programs" ON)
# reports/ inlines the Vega packages pinned in package-lock.json, so configuring it needs
# node_modules (npm ci, hence node, npm and the registry once). OFF builds everything else
# from Debian's C++ packages alone, e.g. on cluster compute nodes that only run workers and
# tunes; `teamtune report`, `replay` and `match --replay` then say so and exit 2.
option(TEAMTUNE_REPORTS "Build the HTML report and replay viewer (reports/: needs node, npm and node_modules)" ON)

include(cmake/teamtune_options.cmake)
include(cmake/teamtune_dependencies.cmake)

add_subdirectory(base)
add_subdirectory(pitch)
add_subdirectory(gng)
add_subdirectory(evaluator)
add_subdirectory(agent)
add_subdirectory(db)
add_subdirectory(simcore)
add_subdirectory(measure)
add_subdirectory(learning)
add_subdirectory(process)
add_subdirectory(execution)
add_subdirectory(tuner)
add_subdirectory(analysis)
if(TEAMTUNE_REPORTS)
  add_subdirectory(reports)
  add_subdirectory(serve)
endif()
add_subdirectory(app)

if(TEAMTUNE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TEAMTUNE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TEAMTUNE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
