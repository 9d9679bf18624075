// teamtune worker (internal): one worker process of the tuner's pool; match requests on
// stdin, results on stdout, one JSON line each (execution/worker.h).
#include <iostream>

#include "app/command.h"
#include "execution/worker.h"

namespace teamtune::app {

Command worker_command() {
  return {"worker", "Internal: a match worker of the tuner (requests on stdin, results on stdout)",
          [](CLI::App& sub) -> std::function<int()> {
            auto parent = std::make_shared<pid_t>(0);
            sub.add_option("--parent", *parent, "The coordinator's process id: the worker ends with it");
            sub.group("");  // internal: not listed in teamtune --help
            return [parent] {
              execution::prepare_worker_process(*parent);
              std::ios::sync_with_stdio(false);
              return execution::run_worker(std::cin, std::cout);
            };
          }};
}

}  // namespace teamtune::app
