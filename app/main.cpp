// teamtune: optimisation and analysis of a coordinated soccer team's goal-function weights.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "app/command.h"
#include "base/field_error.h"
#include "execution/mpi_executor.h"

namespace {

std::ostream& quiet_stream() {
  static std::ostream nowhere(nullptr);
  return nowhere;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace teamtune::app;
  CLI::App app{"teamtune: tunes and analyses the goal-function weights of a coordinated RoboCup 3D "
               "soccer team (Mainz Rolling Brains 2005 design) on a deterministic ODE match simulator.",
               "teamtune"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show the help of every subcommand");
  std::function<int()> run;
  for (const Command& command : command_table()) {
    CLI::App* sub = app.add_subcommand(command.name, command.summary);
    auto runner = command.setup(*sub);
    sub->final_callback([&run, runner] { run = runner; });
  }
  // an unknown subcommand would otherwise read as "a subcommand is required"
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    std::string names;
    for (const Command& command : command_table()) {
      known = known || command.name == argv[1];
      names += (names.empty() ? "" : ", ") + command.name;
    }
    if (!known) {
      std::cerr << "teamtune: unknown command '" << argv[1] << "' (commands: " << names << ")\n";
      return kExitBadInput;
    }
  }
  // started by mpirun, every rank meets the same bad input: rank 0 alone says so. The
  // others wait a little before they exit: the launcher kills the whole job when the first
  // rank exits with an error, and on a busy machine that could be before rank 0 has said it.
  const int launcher_rank = teamtune::execution::launcher_rank().value_or(0);
  std::ostream& bad_input = launcher_rank == 0 ? std::cerr : quiet_stream();
  const auto bad_input_exit = [launcher_rank] {
    if (launcher_rank > 0) std::this_thread::sleep_for(std::chrono::seconds(5));
    return kExitBadInput;
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    bad_input << "teamtune: " << e.what() << " (see teamtune --help)\n";
    return bad_input_exit();
  }
  try {
    return run ? run() : kExitBadInput;
  } catch (const std::invalid_argument& e) {
    bad_input << "teamtune: " << e.what() << '\n';
    return bad_input_exit();
  } catch (const teamtune::base::Failure& e) {
    std::cerr << "teamtune: " << e.what() << '\n';
    return kExitCheckFailed;
  } catch (const std::exception& e) {
    // not bad input: this rank's own trouble, so every rank tells its own
    std::cerr << "teamtune: " << (launcher_rank > 0 ? "rank " + std::to_string(launcher_rank) + ": " : "") << "internal error: " << e.what()
              << '\n';
    return 3;
  }
}
