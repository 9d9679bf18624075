// The worker pool with real worker processes: the same results as in-process matches
// for any number of workers, in task order; crashes, kills, hangs and errors retried on
// a fresh worker; a second failure fails the match and stops the batch.
#include "execution/worker_pool.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "tests/db/temp_dir.h"
#include "tuner/objective.h"

namespace teamtune::tuner {
namespace {

using db::testing::TempDir;

simcore::MatchConfig short_matches(double half_seconds) {
  simcore::MatchConfig config;
  config.referee.half_seconds = half_seconds;
  return config;
}

// Tuned (default weights, one scaled situation) against the pool, seeds 1, 2, ...
std::vector<execution::MatchTask> tasks(int count) {
  RunConfig config;
  config.opponents = RunConfig::default_opponents();
  config.matches = count;
  return plan_tasks(match_plan(config.training_seeds(), 2, count), config.opponents, evaluator::Weights::defaults(),
                    "test");
}

execution::WorkerPoolOptions pool_options(int workers, std::vector<std::string> command = {TEAMTUNE_BINARY, "worker"}) {
  execution::WorkerPoolOptions options;
  options.command = std::move(command);
  options.workers = workers;
  options.match_timeout_seconds = 120;
  return options;
}

void expect_same(const std::vector<execution::MatchOutcome>& a, const std::vector<execution::MatchOutcome>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i].played && b[i].played) << "match " << i + 1;
    EXPECT_EQ(a[i].played->hash, b[i].played->hash) << "match " << i + 1;
    EXPECT_EQ(a[i].played->score, b[i].played->score);
    EXPECT_EQ(a[i].played->stats_json, b[i].played->stats_json);
    EXPECT_EQ(a[i].played->stats.possession, b[i].played->stats.possession);
  }
}

TEST(WorkerPool, GivesTheInProcessResultsInTaskOrderForAnyNumberOfWorkers) {
  const simcore::MatchConfig config = short_matches(8);
  const std::vector<execution::MatchTask> batch = tasks(6);
  execution::InProcessExecutor local;
  const std::vector<execution::MatchOutcome> reference = local.play(config, batch);
  execution::WorkerPool one(pool_options(1));
  execution::WorkerPool three(pool_options(3));
  expect_same(one.play(config, batch), reference);
  expect_same(three.play(config, batch), reference);
  // the pool is reusable, and hashes differ between opponents and seeds (not between
  // sides against mrb: the tuned team plays the default weights, the same team)
  expect_same(three.play(config, batch), reference);
  EXPECT_NE(reference[0].played->hash, reference[2].played->hash);
  EXPECT_NE(reference[0].played->hash, reference[4].played->hash);
  EXPECT_EQ(three.started(), 3);
}

// --workers far beyond the batch: only as many workers as it has matches start (1 000
// workers for a 4-match trial took 21.5 s to start instead of about 1 s of matches).
TEST(WorkerPool, OnlyTheWorkersABatchNeedsAreStarted) {
  execution::WorkerPool pool(pool_options(50));
  EXPECT_EQ(pool.started(), 1);
  const simcore::MatchConfig config = short_matches(1);
  const std::vector<execution::MatchTask> batch = tasks(4);
  execution::InProcessExecutor local;
  expect_same(pool.play(config, batch), local.play(config, batch));
  EXPECT_LE(pool.started(), 4);
  EXPECT_EQ(pool.parallelism(), 50);
}

TEST(WorkerPool, AWorkerKilledMidMatchIsReplacedAndTheMatchRetried) {
  // matches of a few tenths of a second each, so that the kill lands in one of them
  // however fast or loaded the machine is; which one does not matter
  const simcore::MatchConfig config = short_matches(60);
  const std::vector<execution::MatchTask> batch = tasks(2);
  execution::WorkerPool pool(pool_options(1));
  const pid_t victim = pool.pids()[0];
  std::thread killer([victim] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    ::kill(victim, SIGKILL);
  });
  const std::vector<execution::MatchOutcome> outcomes = pool.play(config, batch);
  killer.join();
  std::vector<std::string> failures;
  for (const execution::MatchOutcome& outcome : outcomes) failures.insert(failures.end(), outcome.failures.begin(), outcome.failures.end());
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_NE(failures[0].find("was killed by signal 9"), std::string::npos) << failures[0];
  EXPECT_NE(failures[0].find("while playing it"), std::string::npos) << failures[0];
  EXPECT_NE(pool.pids()[0], victim);
  EXPECT_EQ(pool.started(), 2);
  execution::InProcessExecutor local;
  expect_same(outcomes, local.play(config, batch));
}

TEST(WorkerPool, AHangingWorkerIsKilledAfterTheTimeout) {
  TempDir dir;
  const simcore::MatchConfig config = short_matches(5);
  const std::vector<execution::MatchTask> batch = tasks(5);  // only the last has seed 2
  execution::WorkerPoolOptions options = pool_options(2, {TEAMTUNE_FAULT_WORKER, "--hang", "2", "--once", dir.path().string()});
  options.match_timeout_seconds = 1.5;
  execution::WorkerPool pool(options);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<execution::MatchOutcome> outcomes = pool.play(config, batch);
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(1500));
  ASSERT_EQ(outcomes[4].failures.size(), 1u);
  EXPECT_NE(outcomes[4].failures[0].find("within the match timeout of 1.5 s"), std::string::npos) << outcomes[4].failures[0];
  execution::InProcessExecutor local;
  expect_same(outcomes, local.play(config, batch));
}

TEST(WorkerPool, AnErrorIsRetriedToo) {
  TempDir dir;
  const simcore::MatchConfig config = short_matches(5);
  const std::vector<execution::MatchTask> batch = tasks(2);
  execution::WorkerPool pool(pool_options(1, {TEAMTUNE_FAULT_WORKER, "--error", "1", "--once", dir.path().string()}));
  const std::vector<execution::MatchOutcome> outcomes = pool.play(config, batch);
  ASSERT_EQ(outcomes[0].failures.size(), 1u);
  EXPECT_NE(outcomes[0].failures[0].find("reported: injected error"), std::string::npos) << outcomes[0].failures[0];
  EXPECT_TRUE(outcomes[0].played && outcomes[1].played);
}

TEST(WorkerPool, ASecondFailureFailsTheMatchAndStopsTheBatch) {
  const simcore::MatchConfig config = short_matches(5);
  const std::vector<execution::MatchTask> batch = tasks(8);  // seeds 1, 1, 1, 1, 2, 2, 2, 2
  execution::WorkerPool pool(pool_options(1, {TEAMTUNE_FAULT_WORKER, "--crash", "2"}));
  const std::vector<execution::MatchOutcome> outcomes = pool.play(config, batch);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(outcomes[i].played) << i;
  EXPECT_FALSE(outcomes[4].played);
  ASSERT_EQ(outcomes[4].failures.size(), 2u);
  EXPECT_NE(outcomes[4].failures[1].find("test match 5 (seed 2, mrb, tuned left): worker 1"), std::string::npos)
      << outcomes[4].failures[1];
  for (int i = 5; i < 8; ++i) {
    EXPECT_FALSE(outcomes[i].played) << i;
    EXPECT_TRUE(outcomes[i].failures.empty()) << i;
  }
  // and the pool still works afterwards
  const std::vector<execution::MatchTask> fine = tasks(2);
  const std::vector<execution::MatchOutcome> again = pool.play(config, fine);
  EXPECT_TRUE(again[0].played && again[1].played);
}

TEST(WorkerPool, AWorkerThatCannotStartIsAnError) {
  EXPECT_THROW(execution::WorkerPool(pool_options(1, {"/nonexistent/teamtune", "worker"})), std::runtime_error);
}

TEST(WorkerPool, ASecondSignalAbortsAtOnce) {
  int ends[2];
  ASSERT_EQ(::pipe(ends), 0);
  execution::WorkerPoolOptions options = pool_options(2);
  options.cancel_fd = ends[0];
  options.abort_now = [] { return true; };
  execution::WorkerPool pool(options);
  const std::vector<execution::MatchTask> warm_up = tasks(2);  // both workers start (the second on first need)
  ASSERT_EQ(pool.play(short_matches(1), warm_up).size(), 2U);
  const std::vector<pid_t> before = pool.pids();
  ASSERT_EQ(before.size(), 2U);
  for (const pid_t pid : before) ASSERT_GT(pid, 0);
  std::thread signaller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const char byte = 1;
    EXPECT_EQ(::write(ends[1], &byte, 1), 1);
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW(pool.play(short_matches(60), tasks(4)), execution::Aborted);
  signaller.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(3));
  for (const pid_t pid : before) EXPECT_NE(::kill(pid, 0), 0) << "worker " << pid << " still alive";
  ::close(ends[0]);
  ::close(ends[1]);
}

}  // namespace
}  // namespace teamtune::tuner
