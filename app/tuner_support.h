// What the tuner's subcommands (tune, validate, best, reproduce, worker) share: the
// worker pool's options and reading a stored run's config.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "db/reader.h"
#include "simcore/match_config.h"
#include "tuner/run_config.h"
#include "tuner/worker_pool.h"

namespace teamtune::app {

struct ExecutorOptions {
  int workers = 0;            // --workers; 0: one per CPU
  std::string match_timeout;  // --match-timeout; "": 60 s + half the simulated seconds

  void add_to(CLI::App& sub);
  // A pool of `teamtune worker` processes of this very binary.
  std::unique_ptr<tuner::WorkerPool> make_pool(const simcore::MatchConfig& config, int cancel_fd = -1,
                                               std::function<bool()> abort_now = {}) const;
};

// The run's stored config; throws std::invalid_argument naming the file and run.
tuner::RunConfig stored_run_config(const db::Reader& reader, std::int64_t run_id);

}  // namespace teamtune::app
