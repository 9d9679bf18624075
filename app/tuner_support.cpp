#include "app/tuner_support.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "base/files.h"
#include "process/duration.h"
#include "tuner/run_flags.h"
#include "tuner/stored_run.h"

namespace teamtune::app {

void ExecutorOptions::add_to(CLI::App& sub) {
  sub.add_option("--executor", executor,
                 "Where matches are played: local (worker processes on this machine) or mpi (the other ranks of "
                 "the MPI job this command was started in by mpirun or srun; docs/CLUSTER.md)")
      ->check(CLI::IsMember({"local", "mpi"}))
      ->capture_default_str();
  sub.add_option("--workers", workers, "Worker processes playing matches at once (default: one per CPU; local only)")
      ->check(CLI::Range(1, 1024));
  sub.add_option("--match-timeout", match_timeout,
                 "A worker silent this long in one match is killed (an MPI rank: given no further match) and the "
                 "match retried, e.g. 90s, 5m (default: 60 s + half the match's simulated seconds)");
}

std::unique_ptr<execution::MpiWorld> ExecutorOptions::join_cluster() const {
  if (executor != "mpi") return nullptr;
  if (workers != 0) {
    throw std::invalid_argument("--workers " + std::to_string(workers) +
                                ": not with --executor mpi (the job's ranks play; choose how many with mpirun -np)");
  }
  return execution::MpiWorld::join("--executor mpi");
}

std::unique_ptr<execution::MatchExecutor> ExecutorOptions::make_executor(const simcore::MatchConfig& config,
                                                                     execution::MpiWorld* cluster, int cancel_fd,
                                                                     std::function<bool()> abort_now) const {
  const double timeout_seconds = match_timeout.empty() ? execution::default_match_timeout_seconds(config)
                                                       : process::parse_duration(match_timeout, "--match-timeout");
  if (cluster != nullptr) {
    return std::make_unique<execution::MpiExecutor>(*cluster, execution::MpiExecutorOptions{timeout_seconds, cancel_fd, std::move(abort_now)});
  }
  execution::WorkerPoolOptions options;
  options.command = {"/proc/self/exe", "worker"};
  options.workers = workers > 0 ? workers : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  options.match_timeout_seconds = timeout_seconds;
  options.cancel_fd = cancel_fd;
  options.abort_now = std::move(abort_now);
  return std::make_unique<execution::WorkerPool>(std::move(options));
}

StoredRun stored_run_of_kind(const db::Reader& reader, const std::string& name, const std::string& algorithm,
                             const std::string& kind) {
  const db::RunSummary run = reader.existing_run(name);
  StoredRun stored{run.id, tuner::stored_run_config(reader, run.id)};
  if (stored.config.algorithm != algorithm) {
    throw std::invalid_argument(reader.file().string() + ": run '" + run.name + "' is not " + kind +
                                " (its algorithm is " + run.algorithm + ")");
  }
  return stored;
}

void TrialMatchOptions::add_to(CLI::App& sub, const std::string& what) {
  sub.add_option(tuner::kObjectiveFlag, objective,
                 "Terms and weights of the objective, e.g. goals, xg=1,goals=0.5 (terms: " + tuner::term_names() +
                     "; docs/TUNING.md)")
      ->capture_default_str();
  bounded(sub.add_option(tuner::kMatchesFlag, matches, "K: matches per " + what + " (seeds x opponents x both sides)"),
          kMatchCount)
      ->capture_default_str();
  sub.add_option(tuner::kOpponentsFlag, opponents, "Opponent pool, comma-separated: built-in teams or weights files")
      ->delimiter(',')
      ->capture_default_str();
  sub.add_option(tuner::kFirstSeedFlag, first_seed, "First training match seed (then +1, +2, ...): every " + what + " plays the same")
      ->check(kSeed)
      ->capture_default_str();
  config.add_to(sub);
}

void TrialMatchOptions::apply(tuner::RunConfig& run) const {
  run.objective = tuner::Objective::parse(objective, tuner::kObjectiveFlag);
  run.matches = matches;
  run.opponents.clear();
  for (const std::string& opponent : opponents) {
    try {
      run.opponents.push_back(agent::parse_team_spec(opponent));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(tuner::kOpponentsFlag) + ": " + e.what());
    }
  }
  run.first_seed = first_seed;
  run.match_config = config.load();
}

}  // namespace teamtune::app
