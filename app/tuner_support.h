// What the tuner's subcommands (tune, validate, reproduce, shots, worker) share: the
// match executor's options (worker processes or the ranks of an MPI job).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/options.h"
#include "db/reader.h"
#include "simcore/match_config.h"
#include "execution/mpi_executor.h"
#include "tuner/run_config.h"
#include "tuner/tuner.h"
#include "execution/worker_pool.h"

namespace teamtune::app {

struct ExecutorOptions {
  std::string executor = "local";  // --executor: local (worker processes) or mpi (docs/CLUSTER.md)
  int workers = 0;                 // --workers; 0: one per CPU
  std::string match_timeout;       // --match-timeout; "": 60 s + half the simulated seconds

  void add_to(CLI::App& sub);
  // With --executor mpi, joins the MPI job (before anything else: only rank 0 may open the
  // database). The caller returns serve()'s exit code when it is not the coordinator, and
  // keeps the world alive while it plays. Null with --executor local.
  // @throws std::invalid_argument as MpiWorld::join, or for --workers with mpi.
  std::unique_ptr<execution::MpiWorld> join_cluster() const;
  // The executor of matches with `config`: `teamtune worker` processes of this very
  // binary, or the players of `cluster` when it is given.
  std::unique_ptr<execution::MatchExecutor> make_executor(const simcore::MatchConfig& config, execution::MpiWorld* cluster,
                                                      int cancel_fd = -1, std::function<bool()> abort_now = {}) const;
};

// How every trial of a tune, sweep or screen is played and scored: --objective, --matches,
// --opponents, --first-seed and the match config's options, one list for the three.
struct TrialMatchOptions {
  std::string objective = tuner::Objective::defaults().text();
  int matches = tuner::RunConfig{}.matches;
  std::vector<std::string> opponents = tuner::RunConfig::default_opponent_names();
  std::uint64_t first_seed = tuner::RunConfig{}.first_seed;
  MatchConfigOptions config;

  // `what` names a trial in the help: "trial" or "point".
  void add_to(CLI::App& sub, const std::string& what);
  // Sets the config's objective, K, pool, first seed and match config.
  // @throws std::invalid_argument naming the option.
  void apply(tuner::RunConfig& config) const;
};

// A stored run by name or id whose algorithm is `algorithm` (SWEEP, SCREEN), with its
// config. @throws std::invalid_argument naming the file: no such run, or one of another
// kind (`kind` names the wanted one: "a sweep").
struct StoredRun {
  std::int64_t id = 0;
  tuner::RunConfig config;
};
StoredRun stored_run_of_kind(const db::Reader& reader, const std::string& name, const std::string& algorithm,
                             const std::string& kind);

// Plays a tuning run, sweep or screen to its end as `teamtune tune` does: joins the MPI
// job when asked (`request_of` is called on the coordinator only), plays on the executor,
// stops after the trial in flight on a signal, prints the summary and then calls
// `after_summary` (if given) unless `quiet`; returns the command's exit code (128 + the
// signal when stopped).
int play_tuning_run(const ExecutorOptions& executor, bool quiet, const std::function<tuner::TuneRequest()>& request_of,
                    const std::function<void()>& after_summary = {});

}  // namespace teamtune::app
