#include "app/command.h"

namespace teamtune::app {

const std::vector<Command>& command_table() {
  static const std::vector<Command> kCommands{
      match_command(),
      bench_command(),
      learn_command(),
      runs_command(),
      trials_command(),
      skills_command(),
      shots_command(),
      tune_command(),
      sweep_command(),
      screen_command(),
      validate_command(),
      best_command(),
      reproduce_command(),
      worker_command(),
      report_command(),
      replay_command(),
      serve_command(),
  };
  return kCommands;
}

}  // namespace teamtune::app
