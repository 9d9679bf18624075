// report_fixture: writes a fixture trial database for the browser tests and the report
// benchmark (tests/reports/fixture_database.h).
//
//   report_fixture FILE [--trials N] [--second-trials N] [--matches N]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "tests/reports/fixture_database.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: report_fixture FILE [--trials N] [--second-trials N] [--matches N]\n");
    return 2;
  }
  teamtune::reports::testing::FixtureOptions options;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const int value = std::atoi(argv[i + 1]);
    if (flag == "--trials") {
      options.trials = value;
    } else if (flag == "--second-trials") {
      options.second_trials = value;
    } else if (flag == "--matches") {
      options.matches = value;
    } else {
      std::fprintf(stderr, "report_fixture: unknown option %s\n", flag.c_str());
      return 2;
    }
  }
  try {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(std::string(argv[1]) + suffix);
    teamtune::reports::testing::write_fixture_database(argv[1], options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "report_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}
