// teamtune tune with the real binary, real worker processes, the real simulator (short
// matches) and real SQLite files: identical trials for the same command and any
// --workers, resume after SIGKILL at random moments, SIGINT once (the trial in flight is
// finished) and twice (it is dropped), a worker killed in the middle of a match, and a
// run whose first trials all fail.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "db/reader.h"
#include "tests/app/tuning.h"
#include "tests/db/process.h"
#include "tests/db/sample_records.h"

namespace teamtune::app {
namespace {

using db::testing::Child;
using db::testing::TempDir;
using testing::teamtune;
using namespace testing::tuning;

// Each property for NLopt's default search and for CMA-ES with racing (whose trials come
// in generations and whose race stores blocks, decisions and a chosen trial).
class TuneSearch : public ::testing::TestWithParam<std::vector<std::string>> {};

INSTANTIATE_TEST_SUITE_P(Searches, TuneSearch, ::testing::Values(std::vector<std::string>{}, kCmaesWithRace),
                         [](const auto& case_info) { return case_info.param.empty() ? "Nlopt" : "CmaesWithRace"; });

TEST_P(TuneSearch, TheSameCommandGivesIdenticalTrialsForAnyNumberOfWorkers) {
  const std::vector<std::string>& search = GetParam();
  const TempDir dir;
  const std::filesystem::path reference = reference_run(dir, "5", search);
  const auto again = teamtune(shell(tune_arguments(dir / "again.db", "2", "5", search)) + " --quiet");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto one = teamtune(shell(tune_arguments(dir / "one.db", "1", "5", search)));
  ASSERT_EQ(one.exit_code, 0) << one.err;

  const std::vector<StoredTrial> trials = stored_trials(reference);
  ASSERT_EQ(trials.size(), static_cast<std::size_t>(kTrials));
  EXPECT_EQ(stored_trials(dir / "again.db"), trials);
  EXPECT_EQ(stored_trials(dir / "one.db"), trials);
  EXPECT_EQ(stored_validations(dir / "again.db"), stored_validations(reference));
  EXPECT_EQ(stored_validations(dir / "one.db"), stored_validations(reference));
  EXPECT_EQ(race_outcome(dir / "one.db"), race_outcome(reference));
  if (!search.empty()) {
    // the race did race: blocks beyond the trials' own, decisions, a chosen best
    const auto [decisions, chosen] = race_outcome(reference);
    EXPECT_TRUE(chosen.has_value());
    EXPECT_GE(decisions.size(), 3u);
    std::size_t blocks = 0;
    for (const StoredTrial& t : trials) blocks += t.blocks.size();
    EXPECT_GE(blocks, 3u);
  }
  // the search moved: not every trial played the same weights
  std::set<std::uint64_t> points;
  for (const StoredTrial& t : trials) points.insert(t.params_hash);
  EXPECT_GT(points.size(), 5u);
  // one log line per trial when not on a terminal, then the summary and the validations
  EXPECT_NE(one.out.find("trial 1/10: objective "), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("trial 10/10: objective "), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("matches/s; ETA"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("held-out 'best' (4 matches): mean goal difference"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("held-out 'default' (4 matches)"), std::string::npos) << one.out;
  std::vector<std::string> kinds = event_kinds(dir / "one.db");
  std::erase_if(kinds, [](const std::string& kind) { return kind.rfind("race_", 0) == 0; });
  EXPECT_EQ(kinds, (std::vector<std::string>{"started", "finished"}));
}

TEST_P(TuneSearch, SigkillAtFiveRandomMomentsAndResumingEndsWithTheTrialsOfAnUninterruptedRun) {
  const std::vector<std::string>& search = GetParam();
  const TempDir dir;
  const std::filesystem::path reference = reference_run(dir, "5", search);
  const std::vector<StoredTrial> expected = stored_trials(reference);
  const std::filesystem::path file = dir / "killed.db";
  db::sample::SplitMix64 random(6);  // fixed: the same moments every run
  const int expected_units = stored_units(reference);
  int stored = 0;        // trials
  int stored_work = 0;   // trials and race blocks
  int killed_runs = 0;
  int killed_mid_run = 0;
  for (int kill = 0; kill < 5; ++kill) {
    // the first right after process start (before the database exists); the others at a
    // random moment after the resumed run has stored a trial or race block of its own, so that they
    // fall in the middle of the run however fast or loaded the machine is
    Child tune(tune_arguments(file, "2", "5", search));
    if (kill > 0) wait_for_units(file, stored_work + 1);
    const int delay_ms = kill == 0 ? random.below(40) : random.below(250);
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    tune.kill_now();
    const int status = tune.wait();
    const std::string output = tune.output();
    if (WIFSIGNALED(status)) ++killed_runs;
    SCOPED_TRACE("kill " + std::to_string(kill) + " after " + std::to_string(delay_ms) + " ms");
    std::vector<StoredTrial> now;
    try {
      now = stored_trials(file);
    } catch (const std::invalid_argument& e) {
      // killed while it created the database: nothing can have been stored yet
      ASSERT_EQ(stored, 0) << e.what();
    }
    // nothing committed is lost, and what is there is exactly the reference's beginning
    ASSERT_GE(now.size(), static_cast<std::size_t>(stored));
    ASSERT_LE(now.size(), expected.size());
    // (a trial's race blocks may still be missing: compare the trials' own matches)
    for (std::size_t n = 0; n < now.size(); ++n) {
      EXPECT_EQ(now[n].params_hash, expected[n].params_hash);
      EXPECT_EQ(now[n].matches, expected[n].matches);
      EXPECT_TRUE(std::equal(now[n].blocks.begin(), now[n].blocks.end(), expected[n].blocks.begin()));
    }
    // every trial the run reported as done is stored
    for (std::size_t n = now.size() + 1; n <= expected.size(); ++n) {
      EXPECT_EQ(output.find("trial " + std::to_string(n) + "/"), std::string::npos) << output;
    }
    if (!now.empty()) {
      EXPECT_TRUE(db::Reader(file).check().ok());
    }
    const int work = stored_units(file);
    if (WIFSIGNALED(status) && work > stored_work && work < expected_units) ++killed_mid_run;
    stored = static_cast<int>(now.size());
    stored_work = work;
  }
  // most kills hit a run in progress: after new trials were stored, before the last
  EXPECT_GE(killed_runs, 4);
  EXPECT_GE(killed_mid_run, 3);
  const auto last = teamtune(shell(tune_arguments(file, "2", "5", search)));
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_EQ(stored_trials(file), expected);
  EXPECT_EQ(race_outcome(file), race_outcome(reference));
  EXPECT_EQ(stored_validations(file), stored_validations(reference));
  const std::vector<std::string> kinds = event_kinds(file);
  EXPECT_EQ(kinds.front(), "started");
  EXPECT_EQ(kinds.back(), "finished");
  EXPECT_GE(std::count(kinds.begin(), kinds.end(), "resumed"), 1);
}

TEST(TuneCommand, SigintFinishesTheTrialInFlightAndTheSameCommandResumes) {
  const TempDir dir;
  const std::filesystem::path reference = reference_run(dir, "15");
  const std::filesystem::path file = dir / "interrupted.db";
  Child tune(tune_arguments(file, "2", "15"));
  wait_for_trials(file, 2);
  const int before = trial_count(file);
  ::kill(tune.pid(), SIGINT);
  const int status = tune.wait();
  EXPECT_EQ(exit_code(status), 128 + SIGINT) << tune.output();
  const std::vector<StoredTrial> trials = stored_trials(file);
  // the trial in flight was finished and stored, and no other was started
  EXPECT_GE(trials.size(), static_cast<std::size_t>(before + 1));
  EXPECT_LE(trials.size(), static_cast<std::size_t>(before + 2));
  const std::vector<StoredTrial> expected = stored_trials(reference);
  EXPECT_TRUE(std::equal(trials.begin(), trials.end(), expected.begin()));
  const nlohmann::json detail = interruption(file);
  EXPECT_EQ(detail["signal"], "SIGINT");
  EXPECT_EQ(detail["in_flight_trial_stored"], true);
  {
    const db::Reader reader(file);
    EXPECT_TRUE(reader.validations(reader.find_run("small")->id).empty());
  }
  const auto resumed = teamtune(shell(tune_arguments(file, "2", "15")));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("resumed"), std::string::npos) << resumed.out;
  EXPECT_EQ(stored_trials(file), expected);
  EXPECT_EQ(stored_validations(file), stored_validations(reference));
}

TEST(TuneCommand, ASecondSigintStopsAtOnceWithoutTheTrialInFlight) {
  const TempDir dir;
  const std::filesystem::path file = dir / "aborted.db";
  // matches of 2 x 30 s: a trial takes long enough to be caught in flight
  Child tune(tune_arguments(file, "2", "30"));
  wait_for_trials(file, 1);
  const int before = trial_count(file);
  ::kill(tune.pid(), SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ::kill(tune.pid(), SIGINT);
  const int status = tune.wait();
  EXPECT_EQ(exit_code(status), 128 + SIGINT) << tune.output();
  const db::Reader reader(file);
  const auto run = reader.find_run("small");
  // at most the trial that was committed just when we looked
  EXPECT_GE(run->trial_count, before);
  EXPECT_LE(run->trial_count, before + 1);
  const nlohmann::json detail = interruption(file);
  EXPECT_EQ(detail["in_flight_trial_stored"], false);
  EXPECT_EQ(detail["dropped_trial"], run->trial_count + 1);
  EXPECT_TRUE(reader.check().ok());
}

// The worker processes of `coordinator`, from /proc.
std::vector<pid_t> children_of(pid_t coordinator) {
  std::ifstream in("/proc/" + std::to_string(coordinator) + "/task/" + std::to_string(coordinator) + "/children");
  std::vector<pid_t> pids;
  for (pid_t pid; in >> pid;) pids.push_back(pid);
  return pids;
}

TEST(TuneCommand, AWorkerKilledMidMatchIsReplacedTheMatchRetriedAndTheEventStored) {
  const TempDir dir;
  const std::filesystem::path reference = reference_run(dir, "15");
  const std::filesystem::path file = dir / "worker-killed.db";
  Child tune(tune_arguments(file, "1", "15"));
  wait_for_trials(file, 1);
  std::vector<pid_t> workers;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while ((workers = children_of(tune.pid())).empty()) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(workers.size(), 1u);
  // into a match: a worker is idle only while the coordinator commits a trial
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_EQ(::kill(workers[0], SIGKILL), 0);
  EXPECT_EQ(exit_code(tune.wait()), 0) << tune.output();

  EXPECT_EQ(stored_trials(file), stored_trials(reference));
  const db::Reader reader(file);
  const auto run = reader.find_run("small");
  EXPECT_EQ(run->failed_count, 0);
  int retried = 0;
  for (const db::StoredEvent& event : reader.events(run->id)) {
    if (event.kind != "worker_failed") continue;
    const nlohmann::json detail = nlohmann::json::parse(event.detail_json);
    EXPECT_EQ(detail["retried"], true);
    EXPECT_NE(detail["reason"].get<std::string>().find("was killed by signal 9 (Killed) while playing it"),
              std::string::npos)
        << detail.dump();
    ++retried;
  }
  EXPECT_EQ(retried, 1);
}

// A finished run given a larger budget with --extend replays its trials and goes on:
// the same trials, validations included, as a run given that budget from the start; for
// NLopt and CMA-ES (generations of 5: trials 2-6, 7-10). Without --extend the new budget
// is refused with the hint, as are another setting and a budget below what is stored.
TEST(TuneCommand, AFinishedRunExtendedWithALargerBudgetEndsAsARunGivenItFromTheStart) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> searches{
      {{}, "4"}, {{"--algorithm", "CMAES", "--population", "5"}, "6"}};
  for (const auto& [search, first_budget] : searches) {
    const TempDir dir;
    const std::filesystem::path reference = reference_run(dir, "5", search);
    const std::filesystem::path file = dir / "extended.db";
    std::vector<std::string> first = tune_arguments(file, "2", "5", search);
    const auto budget = std::find(first.begin(), first.end(), "--max-evals") + 1;
    *budget = first_budget;
    ASSERT_EQ(teamtune(shell(first) + " --quiet").exit_code, 0);
    ASSERT_EQ(trial_count(file), std::stoi(first_budget));

    const std::string larger = shell(tune_arguments(file, "2", "5", search));
    const auto refused = teamtune(larger + " --quiet");
    EXPECT_EQ(refused.exit_code, 2);
    EXPECT_NE(refused.err.find("(stopping.max_evals: stored " + first_budget +
                               ", given 10); give the same settings to resume it, or add --extend"),
              std::string::npos)
        << refused.err;
    EXPECT_EQ(teamtune(larger + " --quiet --extend --matches 2").exit_code, 2);
    const auto extended = teamtune(larger + " --extend");
    ASSERT_EQ(extended.exit_code, 0) << extended.err;
    EXPECT_NE(extended.out.find("run 'small' extended: stopping.max_evals: stored " + first_budget + ", given 10"),
              std::string::npos)
        << extended.out;
    EXPECT_EQ(stored_trials(file), stored_trials(reference));
    // beside the first session's validations, the extension's best and the default are
    // those of the reference run
    const auto validations = stored_validations(file);
    for (const auto& validation : stored_validations(reference)) {
      EXPECT_NE(std::find(validations.begin(), validations.end(), validation), validations.end()) << std::get<0>(validation);
    }
    EXPECT_EQ(event_kinds(file),
              (std::vector<std::string>{"started", "finished", "extended", "resumed", "finished"}));
    const auto smaller = teamtune(shell(first) + " --quiet --extend");
    EXPECT_EQ(smaller.exit_code, 2);
    EXPECT_NE(smaller.err.find("the run has 10 trials stored, more than --max-evals"), std::string::npos) << smaller.err;
  }
}

// Matches that cannot finish (a timeout far shorter than a match) fail every trial: the
// run stops after its first three instead of spending its budget, exits 1, says why
// and is marked failed with its three failed trials stored.
TEST(TuneCommand, ARunWhoseFirstTrialsAllFailStopsThereAndExits1) {
  const TempDir dir;
  const std::filesystem::path file = dir / "failing.db";
  const auto out = teamtune("tune --db " + file.string() +
                            " --run failing --max-evals 50 --matches 2 --half-seconds 30 --opponents chaser "
                            "--validation-matches 2 --workers 1 --match-timeout 0.05s");
  EXPECT_EQ(out.exit_code, 1) << out.err;
  EXPECT_NE(out.err.find("run 'failing' in " + file.string() + ": its first 3 trials all failed, so it stops here"),
            std::string::npos)
      << out.err;
  EXPECT_NE(out.err.find("within the match timeout of 0.05 s"), std::string::npos) << out.err;
  EXPECT_NE(out.out.find("trial 1/50: failed after"), std::string::npos) << out.out;
  const db::Reader reader(file);
  const auto run = reader.find_run("failing");
  ASSERT_TRUE(run);
  EXPECT_EQ(run->trial_count, 3);
  EXPECT_EQ(run->failed_count, 3);
  EXPECT_EQ(run->status, db::RunStatus::kFailed);
}

}  // namespace
}  // namespace teamtune::app
