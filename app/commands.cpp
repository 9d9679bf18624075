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
  };
  return kCommands;
}

}  // namespace teamtune::app
