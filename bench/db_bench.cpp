// The trial database's two performance targets (issue 5), with the figures in
// docs/PERFORMANCE.md:
//   - committing one trial with 32 matches: median <= 2 ms
//   - `teamtune trials --top 10` on 10 000 trials x 32 matches: <= 50 ms, end to end
// Per-iteration times are kept, so the median (not only Google Benchmark's mean) is
// reported as the counter median_ms.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "db/reader.h"
#include "db/writer.h"
#include "tests/db/sample_records.h"

extern char** environ;

namespace {

using namespace teamtune::db;
namespace fs = std::filesystem;

constexpr int kMatches = 32;
constexpr int kFixtureTrials = 10000;
constexpr int kSituations = 8;
constexpr int kGoals = 10;

// A trial as the tuner would store it: 8 situations x 10 goal functions, 32 matches.
TrialRecord realistic_trial(int number) {
  TrialRecord trial = sample::trial(number, kMatches);
  trial.params.clear();
  sample::SplitMix64 random(static_cast<std::uint64_t>(number));
  for (int s = 0; s < kSituations; ++s) {
    for (int g = 0; g < kGoals; ++g) {
      trial.params.push_back({"situation_" + std::to_string(s), "goal_" + std::to_string(g), random.uniform()});
    }
  }
  return trial;
}

void report_median(benchmark::State& state, std::vector<double> seconds) {
  std::sort(seconds.begin(), seconds.end());
  state.counters["median_ms"] = seconds[seconds.size() / 2] * 1e3;
  state.counters["p90_ms"] = seconds[seconds.size() * 9 / 10] * 1e3;
}

fs::path scratch_directory() {
  std::string pattern = (fs::temp_directory_path() / "teamtune_db_bench_XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

// One trial with its 32 matches committed per iteration, into a database that grows.
void BM_RecordTrial32Matches(benchmark::State& state, Durability durability) {
  const fs::path dir = scratch_directory();
  {
    Writer writer(dir / "bench.db", durability);
    const RunHandle run = writer.create_or_find_run(sample::run("bench", kMatches));
    std::vector<TrialRecord> trials;
    for (int number = 1; number <= 500; ++number) trials.push_back(realistic_trial(number));
    std::vector<double> seconds;
    int next = 0;
    for (auto _ : state) {
      TrialRecord& trial = trials[static_cast<std::size_t>(next % 500)];
      trial.number = ++next;
      const auto start = std::chrono::steady_clock::now();
      benchmark::DoNotOptimize(writer.record_trial(run.id, trial));
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    report_median(state, seconds);
    state.SetItemsProcessed(state.iterations());
  }
  fs::remove_all(dir);
}
BENCHMARK_CAPTURE(BM_RecordTrial32Matches, synced, Durability::kSynced)->Iterations(400)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RecordTrial32Matches, process_crash_safe, Durability::kProcessCrashSafe)
    ->Iterations(400)
    ->Unit(benchmark::kMillisecond);

// The 10 000 x 32 database, made once and kept in the build directory (about 200 MB).
const fs::path& fixture() {
  static const fs::path file = [] {
    const char* override_path = std::getenv("TEAMTUNE_BENCH_DB");
    const fs::path path = override_path != nullptr ? fs::path(override_path) : fs::path(TEAMTUNE_BENCH_FIXTURE);
    if (fs::exists(path)) {
      const Reader reader(path);
      const auto run = reader.find_run("fixture");
      if (run && run->trial_count == kFixtureTrials) return path;
      fs::remove(path);
    }
    std::fprintf(stderr, "db_bench: writing %d trials x %d matches to %s ...\n", kFixtureTrials, kMatches,
                 path.c_str());
    Writer writer(path, Durability::kProcessCrashSafe);
    const RunHandle run = writer.create_or_find_run(sample::run("fixture", kMatches));
    for (int number = 1; number <= kFixtureTrials; ++number) writer.record_trial(run.id, realistic_trial(number));
    return path;
  }();
  return file;
}

// The command end to end: process start, open and checks, query, printing.
void BM_TrialsTop10Command(benchmark::State& state) {
  const std::string file = fixture().string();
  std::vector<std::string> arguments{TEAMTUNE_BINARY, "trials", "--db", file, "--run", "fixture", "--top", "10"};
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<double> seconds;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    pid_t pid = 0;
    if (::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
      state.SkipWithError("cannot start teamtune");
      break;
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      state.SkipWithError("teamtune trials failed");
      break;
    }
  }
  posix_spawn_file_actions_destroy(&actions);
  if (!seconds.empty()) report_median(state, seconds);
}
BENCHMARK(BM_TrialsTop10Command)->Iterations(50)->Unit(benchmark::kMillisecond);

// The same query in process: what the command costs beyond starting a process.
void BM_TrialsTop10Reader(benchmark::State& state) {
  const fs::path& file = fixture();
  std::vector<double> seconds;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const Reader reader(file);
    benchmark::DoNotOptimize(reader.trials(1, TrialOrder::kObjective, 10));
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  report_median(state, seconds);
}
BENCHMARK(BM_TrialsTop10Reader)->Iterations(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
