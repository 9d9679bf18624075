# Third-party libraries, all from Debian packages (dev.sh installs them).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode>=0.16)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# cairo (libcairo2-dev): the PNG pictures of learning/ (trajectories, learning curve).
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
# NLopt's C++ build (libnlopt-cxx-dev): the tuner's search; only tuner/ links it. Its CMake
# package shares the name NLopt with the C library's, so pkg-config tells them apart.
pkg_check_modules(NLOPT_CXX REQUIRED IMPORTED_TARGET nlopt_cxx>=2.7)
# pagmo (libpagmo-dev): the tuner's CMA-ES (tuner/search_cmaes.cpp); only tuner/ links it.
# 2.18 is Debian's: its cmaes has no batch evaluator, which search_cmaes.cpp works around.
# Its config finds Boost's serialization and Eigen itself.
find_package(pagmo 2.18 REQUIRED CONFIG)
# Open MPI (libopenmpi-dev, openmpi-bin for mpirun): the cluster executor
# (execution/mpi_executor.cpp, its only includer); only execution/ links it. Its C API, from C++:
# MPI's C++ bindings are gone from the standard.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI 3.0 REQUIRED COMPONENTS CXX)
# Boost's headers (libboost-dev): the ziggurat normal variates of simcore's Random.
find_package(Boost 1.74 REQUIRED CONFIG)
find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(spdlog REQUIRED CONFIG)
# SQLiteCpp (libsqlitecpp-dev) finds SQLite3 (libsqlite3-dev) itself: SQLite::SQLite3.
find_package(SQLiteCpp REQUIRED CONFIG)
find_package(Threads REQUIRED)
if(TEAMTUNE_BUILD_TESTS)
  find_package(GTest REQUIRED CONFIG)
endif()
if(TEAMTUNE_BUILD_BENCH)
  find_package(benchmark REQUIRED CONFIG)
endif()
