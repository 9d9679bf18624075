// The tuner's performance targets (issue 6, docs/PERFORMANCE.md, "Tuner"):
//
//   overhead  a tuning run on one worker process: the tuner's own time per trial (the
//             search, the database commit, the pipes and JSON of the worker protocol)
//             against the match time the worker measured; target <= 1 %
//   scaling   the same batch of matches on a pool of 1 and of 2 worker processes, runs
//             interleaved; matches/s and their ratio; target >= 1.8x on 2 cores
//
//   population  (with --search cmaes-race) whole tuning runs of CMA-ES, its generations
//             played as batches, on 1 and 2 workers: matches/s of the run; target >= 1.8x
//
//   tuner_bench [--trials N] [--matches K] [--half-seconds S] [--runs R] [--batch M]
//               [--search nlopt|cmaes-race] [--json]
//
// --search cmaes-race: CMA-ES (population 6) with racing (level 0.05, up to 4 blocks,
// a final race of 3 on 2 blocks); the overhead then counts every block's matches.
//
// Real worker processes of the teamtune binary, real matches (mrb against the default
// pool), a real trial database in a temporary directory.
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "base/statistics.h"
#include "db/reader.h"
#include "tuner/match_plan.h"
#include "tuner/objective.h"
#include "tuner/search.h"
#include "process/progress.h"
#include "tuner/tuner.h"
#include "execution/worker_pool.h"

namespace {

using namespace teamtune;
using Clock = std::chrono::steady_clock;

struct Options {
  int trials = 10;
  int matches = 8;
  double half_seconds = 30;
  int runs = 3;
  int batch = 16;
  std::string search = "nlopt";
  bool json = false;
};

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

execution::WorkerPool make_pool(int workers) {
  execution::WorkerPoolOptions options;
  options.command = {TEAMTUNE_BINARY, "worker"};
  options.workers = workers;
  options.match_timeout_seconds = 600;
  return execution::WorkerPool(std::move(options));
}

tuner::RunConfig run_config(const Options& options) {
  tuner::RunConfig config;
  config.opponents = tuner::RunConfig::default_opponents();
  config.matches = options.matches;
  config.match_config.referee.half_seconds = options.half_seconds;
  config.validation_matches = 0;
  config.stopping.max_evals = options.trials;
  if (options.search == "cmaes-race") {
    config.algorithm = tuner::kCmaesAlgorithm;
    config.population = 6;
    config.race = tuner::RaceRules{.level = 0.05, .max_blocks = 4, .final_candidates = 3, .final_blocks = 2};
  }
  return config;
}

struct Overhead {
  double session = 0;     // s, the whole tune() call
  double trials = 0;      // s, sum of the trials' wall time (executor.play: matches + IPC)
  double matches = 0;     // s, sum of the matches' wall time measured inside the worker
  int match_count = 0;
  double ipc() const { return trials - matches; }
  double coordinator() const { return session - trials; }
  double fraction() const { return (session - matches) / matches; }
};

// One run of `trials` trials on one worker: everything but match time is overhead.
Overhead overhead_run(const Options& options, const std::filesystem::path& file, int run) {
  execution::WorkerPool pool = make_pool(1);
  std::ostringstream log;
  process::Progress progress(process::ProgressMode::kQuiet, log);
  tuner::TuneRequest request{file, "overhead-" + std::to_string(run), run_config(options)};
  request.config.seed = static_cast<std::uint64_t>(run + 1);
  const auto start = Clock::now();
  const tuner::TuneOutcome outcome = tuner::tune(request, pool, progress, nullptr);
  Overhead result;
  result.session = seconds_since(start);
  const db::Reader reader(file);
  for (const db::TrialSummary& trial : reader.trials(outcome.run_id, db::TrialOrder::kNumber)) {
    // every block: the trial's own (block 0) and, with racing, the race's
    for (const db::StoredBlock& block : reader.blocks(trial.id, true)) {
      result.trials += block.wall_seconds;
      for (const db::MatchRow& match : block.matches) {
        result.matches += match.wall_seconds;
        ++result.match_count;
      }
    }
  }
  return result;
}

// Matches per second of a whole tuning run on `workers` (trials and race blocks).
double run_rate(const Options& options, const std::filesystem::path& file, int workers, int run) {
  execution::WorkerPool pool = make_pool(workers);
  std::ostringstream log;
  process::Progress progress(process::ProgressMode::kQuiet, log);
  tuner::TuneRequest request{file, "rate-" + std::to_string(workers) + "-" + std::to_string(run), run_config(options)};
  const auto start = Clock::now();
  const tuner::TuneOutcome outcome = tuner::tune(request, pool, progress, nullptr);
  const double wall = seconds_since(start);
  const db::Reader reader(file);
  int matches = 0;
  for (const db::TrialSummary& trial : reader.trials(outcome.run_id, db::TrialOrder::kNumber)) {
    for (const db::StoredBlock& block : reader.blocks(trial.id)) matches += block.match_count;
  }
  return matches / wall;
}

// Matches per second of `pool` on one batch.
double throughput(execution::WorkerPool& pool, const simcore::MatchConfig& config,
                  const std::vector<execution::MatchTask>& tasks) {
  const auto start = Clock::now();
  const std::vector<execution::MatchOutcome> outcomes = pool.play(config, tasks);
  const double wall = seconds_since(start);
  for (const execution::MatchOutcome& outcome : outcomes) {
    if (!outcome.played) throw std::runtime_error("a bench match failed");
  }
  return static_cast<double>(tasks.size()) / wall;
}

// Every measurement's figures, one entry per run (the report gives their medians).
struct Figures {
  // overhead
  std::vector<double> fractions;
  std::vector<double> ipc_per_trial;
  std::vector<double> coordinator_per_trial;
  std::vector<double> match_seconds;
  // scaling
  std::vector<double> rate_one;
  std::vector<double> rate_two;
  std::vector<double> ratios;
  // population (--search cmaes-race only)
  std::vector<double> run_one;
  std::vector<double> run_two;
  std::vector<double> run_ratios;
};

// overhead: a few tuning runs on one worker
void measure_overhead(const Options& options, const std::filesystem::path& dir, Figures& figures) {
  std::vector<Overhead> overheads;
  for (int r = 0; r < options.runs; ++r) {
    overheads.push_back(overhead_run(options, dir / "overhead.db", r));
    if (!options.json) std::cerr << "tuner_bench: overhead run " << r + 1 << "/" << options.runs << " done\n";
  }
  for (const Overhead& o : overheads) {
    figures.fractions.push_back(o.fraction());
    figures.ipc_per_trial.push_back(o.ipc() / options.trials);
    figures.coordinator_per_trial.push_back(o.coordinator() / options.trials);
    figures.match_seconds.push_back(o.matches / o.match_count);
  }
}

// scaling: one batch on 1 and on 2 workers, interleaved
void measure_scaling(const Options& options, const tuner::RunConfig& config, Figures& figures) {
  tuner::RunConfig batch_config = config;
  batch_config.matches = options.batch;
  const std::vector<execution::MatchTask> tasks =
      tuner::plan_tasks(tuner::match_plan(batch_config.training_seeds(), 2, options.batch), config.opponents,
                        evaluator::Weights::defaults(), "bench");
  execution::WorkerPool one = make_pool(1);
  execution::WorkerPool two = make_pool(2);
  for (int r = 0; r < options.runs; ++r) {
    figures.rate_one.push_back(throughput(one, config.match_config, tasks));
    figures.rate_two.push_back(throughput(two, config.match_config, tasks));
    if (!options.json) std::cerr << "tuner_bench: scaling run " << r + 1 << "/" << options.runs << " done\n";
  }
  for (int r = 0; r < options.runs; ++r) figures.ratios.push_back(figures.rate_two[r] / figures.rate_one[r]);
}

// population: whole runs on 1 and 2 workers, interleaved
void measure_population(const Options& options, const std::filesystem::path& dir, Figures& figures) {
  for (int r = 0; r < options.runs; ++r) {
    figures.run_one.push_back(run_rate(options, dir / "rate.db", 1, r));
    figures.run_two.push_back(run_rate(options, dir / "rate.db", 2, r));
    figures.run_ratios.push_back(figures.run_two.back() / figures.run_one.back());
    if (!options.json) std::cerr << "tuner_bench: population run " << r + 1 << "/" << options.runs << " done\n";
  }
}

void print_json(const Options& options, const Figures& figures) {
  nlohmann::json out{{"trials", options.trials},
                     {"matches_per_trial", options.matches},
                     {"half_seconds", options.half_seconds},
                     {"runs", options.runs},
                     {"match_wall_seconds", base::median(figures.match_seconds)},
                     {"overhead_fraction", base::median(figures.fractions)},
                     {"ipc_seconds_per_trial", base::median(figures.ipc_per_trial)},
                     {"coordinator_seconds_per_trial", base::median(figures.coordinator_per_trial)},
                     {"batch", options.batch},
                     {"matches_per_second_1_worker", base::median(figures.rate_one)},
                     {"matches_per_second_2_workers", base::median(figures.rate_two)},
                     {"speedup_2_workers", base::median(figures.ratios)},
                     {"search", options.search}};
  if (!figures.run_ratios.empty()) {
    out["run_matches_per_second_1_worker"] = base::median(figures.run_one);
    out["run_matches_per_second_2_workers"] = base::median(figures.run_two);
    out["run_speedup_2_workers"] = base::median(figures.run_ratios);
  }
  std::cout << out.dump(2) << '\n';
}

void print_table(const Options& options, const Figures& figures, double simulated_seconds) {
  std::printf("medians of %d runs; matches of 2 x %.0f s (%.0f simulated s), mrb against mrb and chaser\n", options.runs,
              options.half_seconds, simulated_seconds);
  std::printf("overhead, %d trials x %d matches on 1 worker (%s):\n", options.trials, options.matches,
              options.search.c_str());
  std::printf("  match time (in the worker)     %8.3f s per match\n", base::median(figures.match_seconds));
  std::printf("  pipes + worker protocol        %8.2f ms per trial\n", 1e3 * base::median(figures.ipc_per_trial));
  std::printf("  search + database + coordinator %7.2f ms per trial\n", 1e3 * base::median(figures.coordinator_per_trial));
  std::printf("  overhead / match time          %8.3f %%   (target <= 1 %%)\n", 100 * base::median(figures.fractions));
  std::printf("scaling, a batch of %d matches:\n", options.batch);
  std::printf("  1 worker                       %8.3f matches/s\n", base::median(figures.rate_one));
  std::printf("  2 workers                      %8.3f matches/s\n", base::median(figures.rate_two));
  std::printf("  speed-up                       %8.2f x   (target >= 1.8 x)\n", base::median(figures.ratios));
  if (!figures.run_ratios.empty()) {
    std::printf("whole %s runs (generations as batches):\n", options.search.c_str());
    std::printf("  1 worker                       %8.3f matches/s\n", base::median(figures.run_one));
    std::printf("  2 workers                      %8.3f matches/s\n", base::median(figures.run_two));
    std::printf("  speed-up                       %8.2f x   (target >= 1.8 x)\n", base::median(figures.run_ratios));
  }
}

int run(const Options& options) {
  char pattern[] = "/tmp/teamtune_tuner_bench_XXXXXX";
  if (::mkdtemp(pattern) == nullptr) throw std::runtime_error("mkdtemp failed");
  const std::filesystem::path dir = pattern;
  const tuner::RunConfig config = run_config(options);
  Figures figures;
  measure_overhead(options, dir, figures);
  measure_scaling(options, config, figures);
  if (options.search != "nlopt") measure_population(options, dir, figures);
  std::filesystem::remove_all(dir);
  if (options.json) {
    print_json(options, figures);
  } else {
    print_table(options, figures, 2 * (options.half_seconds + config.match_config.referee.wait_before_kick_off));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--json") {
        options.json = true;
        continue;
      }
      if (i + 1 >= argc) throw std::invalid_argument(flag + ": needs a value");
      const std::string value = argv[++i];
      if (flag == "--trials") options.trials = std::stoi(value);
      else if (flag == "--matches") options.matches = std::stoi(value);
      else if (flag == "--half-seconds") options.half_seconds = std::stod(value);
      else if (flag == "--runs") options.runs = std::stoi(value);
      else if (flag == "--batch") options.batch = std::stoi(value);
      else if (flag == "--search") {
        if (value != "nlopt" && value != "cmaes-race") throw std::invalid_argument("--search: nlopt or cmaes-race, not " + value);
        options.search = value;
      }
      else throw std::invalid_argument("unknown option " + flag);
    }
    if (options.trials < 1 || options.matches < 1 || options.runs < 1 || options.batch < 1 || !(options.half_seconds > 0)) {
      throw std::invalid_argument("--trials, --matches, --runs, --batch and --half-seconds must be positive");
    }
    return run(options);
  } catch (const std::invalid_argument& e) {
    std::cerr << "tuner_bench: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tuner_bench: " << e.what() << '\n';
    return 1;
  }
}
