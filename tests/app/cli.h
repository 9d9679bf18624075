// Runs the real teamtune binary for command-line tests.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace teamtune::app::testing {

struct CommandOutput {
  int exit_code = -1;
  std::string out;
  std::string err;
  int err_lines() const {
    int lines = 0;
    for (char c : err) lines += c == '\n' ? 1 : 0;
    return lines;
  }
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The binary under test: the build's, or TEAMTUNE_TEST_BINARY when set (the same tests
// run against another build, e.g. one from before a fix).
inline std::string teamtune_binary() {
  const char* other = std::getenv("TEAMTUNE_TEST_BINARY");
  return other != nullptr && *other != '\0' ? other : TEAMTUNE_BINARY;
}

// `arguments` is a shell fragment appended to the binary's path.
inline CommandOutput teamtune(const std::string& arguments) {
  static int counter = 0;
  const std::string base = ::testing::TempDir() + "/teamtune_cli_" + std::to_string(::getpid()) + "_" +
                           std::to_string(counter++);
  const std::string command = teamtune_binary() + " " + arguments + " > " + base + ".out 2> " + base + ".err";
  const int status = std::system(command.c_str());
  CommandOutput output;
  output.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  output.out = read_file(base + ".out");
  output.err = read_file(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return output;
}

}  // namespace teamtune::app::testing
