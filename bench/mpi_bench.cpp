// The cluster executor's performance targets (docs/PERFORMANCE.md, "MPI"), run as an MPI
// job:
//
//   dispatch    mpirun --oversubscribe -np N mpi_bench dispatch [--tasks T] [--batch B] [--runs R]
//               rank 0 hands out batches of B tasks and collects their results through
//               the real MpiExecutor; the players answer each request at once with a real
//               match result played at their start (matches that cost nothing), so what is
//               measured is the dispatch: tasks/s (target >= 5 000) and rank 0's CPU time
//               per task
//   efficiency  mpirun --oversubscribe -np 3 mpi_bench efficiency [--matches M] [--half-seconds S] [--runs R]
//               one batch of M real matches on the two MPI players and on a local pool of
//               two worker processes, runs interleaved: matches/s and their ratio
//               (target >= 0.95)
//
//   [--json]: one JSON object on stdout instead of the table.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agent/team.h"
#include "base/statistics.h"
#include "measure/play_match.h"
#include "execution/mpi_executor.h"
#include "tuner/objective.h"
#include "tuner/run_config.h"
#include "execution/worker_pool.h"

namespace {

using namespace teamtune;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string mode;
  int tasks = 20000;
  int batch = 96;  // a generation of 6 trials of 16 matches
  int matches = 48;
  double half_seconds = 60;
  int runs = 3;
  bool json = false;
};

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

double cpu_seconds() {
  timespec now{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

std::vector<execution::MatchTask> bench_tasks(int count) {
  tuner::RunConfig config;
  config.opponents = tuner::RunConfig::default_opponents();
  config.matches = count;
  return tuner::plan_tasks(tuner::match_plan(config.training_seeds(), 2, count), config.opponents,
                           evaluator::Weights::defaults(), "bench");
}

void check_played(const std::vector<execution::MatchOutcome>& outcomes) {
  for (const execution::MatchOutcome& outcome : outcomes) {
    if (!outcome.played) throw std::runtime_error("a bench match failed");
  }
}

int dispatch(const Options& options, execution::MpiWorld& world) {
  simcore::MatchConfig config;
  config.referee.half_seconds = 1;
  if (!world.coordinator()) {
    // one real result, played once: every answer carries it, under the request's id (read
    // from where RequestWriter puts it: the players share the coordinator's two cores here,
    // so they do no more than they must)
    const agent::TeamSpec mrb = agent::parse_team_spec("mrb");
    const std::string rest = ",\"result\":" + measure::play_match(config, 1, mrb, mrb).result.to_json().dump() + "}";
    return world.serve([&rest](const std::string& request) {
      const std::string prefix = "{\"id\":";
      if (request.compare(0, prefix.size(), prefix) != 0) throw std::runtime_error("a request without its id first");
      return prefix + std::to_string(std::stol(request.substr(prefix.size(), 24))) + rest;
    });
  }
  execution::MpiExecutor executor(world, execution::MpiExecutorOptions{});
  const std::vector<execution::MatchTask> tasks = bench_tasks(options.batch);
  // what one task costs rank 0 outside MPI: writing its request, reading its answer
  const agent::TeamSpec mrb = agent::parse_team_spec("mrb");
  const std::string answer = nlohmann::json{{"id", 1}, {"result", measure::play_match(config, 1, mrb, mrb).result.to_json()}}.dump();
  execution::RequestWriter writer(config);
  std::size_t request_bytes = 0;
  const auto encode_start = Clock::now();
  for (int i = 0; i < 1000; ++i) request_bytes = writer.line(1, tasks[i % tasks.size()]).size();
  const double encode_seconds = seconds_since(encode_start) / 1000;
  const auto read_start = Clock::now();
  for (int i = 0; i < 1000; ++i) {
    if (!execution::read_answer(answer, 1).played) throw std::runtime_error("the bench answer does not read");
  }
  const double read_seconds = seconds_since(read_start) / 1000;
  const int batches = std::max(1, options.tasks / options.batch);
  std::vector<double> rates;
  std::vector<double> cpu_per_task;
  for (int run = 0; run < options.runs; ++run) {
    const auto start = Clock::now();
    const double cpu_start = cpu_seconds();
    for (int b = 0; b < batches; ++b) check_played(executor.play(config, tasks));
    const double wall = seconds_since(start);
    const double count = static_cast<double>(batches) * options.batch;
    rates.push_back(count / wall);
    cpu_per_task.push_back((cpu_seconds() - cpu_start) / count);
  }
  const double rate = base::median(rates);
  const double cpu = base::median(cpu_per_task);
  if (options.json) {
    std::cout << nlohmann::json{{"ranks", world.size()}, {"batch", options.batch}, {"tasks_per_run", batches * options.batch},
                                {"tasks_per_second", rate}, {"coordinator_cpu_seconds_per_task", cpu},
                                {"request_bytes", request_bytes}, {"answer_bytes", answer.size()},
                                {"encode_seconds", encode_seconds}, {"read_seconds", read_seconds}}
                     .dump()
              << '\n';
  } else {
    std::printf("dispatch through MPI: %d ranks (%d players), batches of %d, %d tasks per run, medians of %d runs\n",
                world.size(), world.size() - 1, options.batch, batches * options.batch, options.runs);
    std::printf("  tasks dispatched and collected: %.0f /s (target >= 5000)\n", rate);
    std::printf("  rank 0 CPU time per task:       %.1f us\n", cpu * 1e6);
    std::printf("  of which writing the request:   %.1f us (%zu bytes), reading the answer %.1f us (%zu bytes)\n",
                encode_seconds * 1e6, request_bytes, read_seconds * 1e6, answer.size());
  }
  return 0;
}

int efficiency(const Options& options, execution::MpiWorld& world) {
  if (!world.coordinator()) return world.serve();
  if (world.size() != 3) throw std::invalid_argument("efficiency: run it with mpirun -np 3 (one coordinator, two players)");
  simcore::MatchConfig config;
  config.referee.half_seconds = options.half_seconds;
  execution::MpiExecutor mpi(world, execution::MpiExecutorOptions{.match_timeout_seconds = 600, .cancel_fd = -1, .abort_now = {}});
  execution::WorkerPoolOptions pool_options;
  pool_options.command = {TEAMTUNE_BINARY, "worker"};
  pool_options.workers = 2;
  pool_options.match_timeout_seconds = 600;
  execution::WorkerPool pool(std::move(pool_options));
  const std::vector<execution::MatchTask> tasks = bench_tasks(options.matches);
  std::vector<double> pool_rates;
  std::vector<double> mpi_rates;
  std::vector<double> ratios;
  std::vector<double> match_seconds;
  const auto rate_of = [&](execution::MatchExecutor& executor) {
    const auto start = Clock::now();
    const std::vector<execution::MatchOutcome> outcomes = executor.play(config, tasks);
    const double wall = seconds_since(start);
    check_played(outcomes);
    for (const execution::MatchOutcome& outcome : outcomes) match_seconds.push_back(outcome.played->wall_seconds);
    return static_cast<double>(tasks.size()) / wall;
  };
  for (int run = 0; run < options.runs; ++run) {
    pool_rates.push_back(rate_of(pool));
    mpi_rates.push_back(rate_of(mpi));
    ratios.push_back(mpi_rates.back() / pool_rates.back());
    if (!options.json) std::cerr << "mpi_bench: efficiency run " << run + 1 << "/" << options.runs << " done\n";
  }
  if (options.json) {
    std::cout << nlohmann::json{{"matches", options.matches},
                                {"half_seconds", options.half_seconds},
                                {"match_seconds", base::median(match_seconds)},
                                {"workers_2_matches_per_second", base::median(pool_rates)},
                                {"mpi_3_ranks_matches_per_second", base::median(mpi_rates)},
                                {"ratio", base::median(ratios)}}
                     .dump()
              << '\n';
  } else {
    std::printf("a batch of %d matches (halves of %g s; a match takes %.3f s), medians of %d interleaved runs\n",
                options.matches, options.half_seconds, base::median(match_seconds), options.runs);
    std::printf("  --workers 2:                 %.3f matches/s\n", base::median(pool_rates));
    std::printf("  MPI, 3 ranks (2 players):    %.3f matches/s\n", base::median(mpi_rates));
    std::printf("  ratio MPI / workers:         %.3f (target >= 0.95)\n", base::median(ratios));
  }
  return 0;
}

Options parse(int argc, char** argv) {
  Options options;
  if (argc < 2) throw std::invalid_argument("usage: mpi_bench dispatch|efficiency [options] (see bench/mpi_bench.cpp)");
  options.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string flag = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(flag + ": needs a value");
      return argv[++i];
    };
    if (flag == "--tasks") options.tasks = std::stoi(value());
    else if (flag == "--batch") options.batch = std::stoi(value());
    else if (flag == "--matches") options.matches = std::stoi(value());
    else if (flag == "--half-seconds") options.half_seconds = std::stod(value());
    else if (flag == "--runs") options.runs = std::stoi(value());
    else if (flag == "--json") options.json = true;
    else throw std::invalid_argument("unknown option " + flag);
  }
  if (options.mode != "dispatch" && options.mode != "efficiency") {
    throw std::invalid_argument("unknown mode '" + options.mode + "' (dispatch or efficiency)");
  }
  if (options.tasks < 1 || options.batch < 1 || options.matches < 1 || options.runs < 1 || options.half_seconds <= 0) {
    throw std::invalid_argument("--tasks, --batch, --matches, --runs and --half-seconds must be positive");
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const std::exception& e) {
    if (execution::launcher_rank().value_or(0) == 0) std::cerr << "mpi_bench: " << e.what() << '\n';
    return 2;
  }
  try {
    const std::unique_ptr<execution::MpiWorld> world = execution::MpiWorld::join("mpi_bench");
    return options.mode == "dispatch" ? dispatch(options, *world) : efficiency(options, *world);
  } catch (const std::exception& e) {
    std::cerr << "mpi_bench: " << e.what() << '\n';
    return 2;
  }
}
