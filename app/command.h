// The teamtune command's table of subcommands (in the style of ninja's subtools and
// CLI11's examples: each subcommand registers its options and returns its runner).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace teamtune::app {

// Exit codes (README.md, "Usage").
inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;

struct Command {
  std::string name;
  std::string summary;
  // Adds the subcommand's options to `sub` and returns the function that runs it
  // once the command line has been parsed.
  std::function<std::function<int()>(CLI::App& sub)> setup;
};

const std::vector<Command>& command_table();

// One entry per file.
Command match_command();
Command bench_command();
Command learn_command();
Command runs_command();
Command trials_command();
Command skills_command();
Command tune_command();
Command sweep_command();
Command screen_command();
Command validate_command();
Command best_command();
Command reproduce_command();
Command worker_command();
Command report_command();
Command replay_command();
Command serve_command();
Command shots_command();

}  // namespace teamtune::app
