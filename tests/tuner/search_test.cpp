// The search and the coordinator with a fake executor whose "matches" score a synthetic
// objective, on real SQLite files: NLopt finds the known optimum, resume replays every
// stored point from the database, a changed point is detected, failures are stored.
#include <SQLiteCpp/SQLiteCpp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "db/reader.h"
#include "simcore/match_result.h"
#include "tests/db/temp_dir.h"
#include "tuner/objective.h"
#include "tuner/stored_run.h"
#include "tuner/tuner.h"

namespace teamtune::tuner {
namespace {

using db::testing::TempDir;
using evaluator::GoalId;
using evaluator::TacticalSituation;

// The three tuned weights and the optimum of the synthetic objective.
constexpr TacticalSituation kSituation = TacticalSituation::kOursAttack;
const std::vector<GoalId> kGoals{GoalId::kPossession, GoalId::kShotChance, GoalId::kMaintain};
const std::vector<double> kTarget{0.3, 0.7, 0.55};

// Plays no match: the tuned team's "possession" is 1 - (squared distance of its weights
// from kTarget), so the objective (possession difference / 4K, no goals) is a smooth
// bowl with its top at kTarget. Its hash depends on the weights and the seed.
class SyntheticExecutor : public execution::MatchExecutor {
 public:
  std::vector<execution::MatchOutcome> play(const simcore::MatchConfig&, std::span<const execution::MatchTask> tasks) override {
    std::vector<execution::MatchOutcome> outcomes;
    for (const execution::MatchTask& task : tasks) {
      ++played_;
      const bool tuned_left = task.left.name == kTunedTeam;
      const evaluator::Weights& w = tuned_left ? task.left.weights : task.right.weights;
      double loss = 0;
      for (std::size_t i = 0; i < kGoals.size(); ++i) loss += std::pow(w.get(kSituation, kGoals[i]) - kTarget[i], 2);
      const double ours = 1 - std::min(1.0, loss);
      execution::PlayedMatch match;
      match.stats.possession = tuned_left ? std::array<double, 2>{ours, 1 - ours} : std::array<double, 2>{1 - ours, ours};
      match.stats_json = simcore::stats_summary_json(match.stats).dump();
      match.hash = db::params_hash(trial_params(w)) ^ task.seed;
      execution::MatchOutcome outcome;
      outcome.played = match;
      outcomes.push_back(outcome);
    }
    return outcomes;
  }
  int parallelism() const override { return 1; }
  int played() const { return played_; }

 private:
  int played_ = 0;
};

// Says "stop" once the executor has played `after` matches.
class StopAfter : public process::StopRequests {
 public:
  StopAfter(const SyntheticExecutor& executor, int after) : executor_(executor), after_(after) {}
  int count() const override { return executor_.played() >= after_ ? 1 : 0; }
  int signal() const override { return count() > 0 ? 2 : 0; }

 private:
  const SyntheticExecutor& executor_;
  int after_;
};

RunConfig synthetic_config(int max_evals) {
  RunConfig config;
  config.opponents = {agent::parse_team_spec("chaser")};
  config.situations = {kSituation};
  config.goals = kGoals;
  // a start away from the optimum, whose fixed non-zero weight keeps the row's scale (no
  // anchor: all three weights are coordinates), whatever the default weights are
  for (int g = 0; g < evaluator::kGoalCount; ++g) config.start.set(kSituation, static_cast<GoalId>(g), 0.1);
  for (const GoalId goal : kGoals) config.start.set(kSituation, goal, 0.5);
  config.start.set(kSituation, GoalId::kBallNearOpponentGoal, 0.8);
  config.matches = 2;
  // the executor's signal is possession alone, which the legacy objective's tie-break weighs
  config.objective = Objective::legacy();
  config.validation_matches = 2;
  config.initial_step = 0.2;
  config.stopping.max_evals = max_evals;
  return config;
}

TuneOutcome run(const std::filesystem::path& file, const RunConfig& config, execution::MatchExecutor& executor,
                const process::StopRequests* stops = nullptr, const std::string& name = "synthetic") {
  std::ostringstream log;
  process::Progress progress(process::ProgressMode::kLines, log);
  return tune({file, name, config}, executor, progress, stops);
}

// (number, params hash, objective) of every stored trial.
std::vector<std::tuple<int, std::uint64_t, std::optional<double>>> trials_of(const std::filesystem::path& file) {
  const db::Reader reader(file);
  std::vector<std::tuple<int, std::uint64_t, std::optional<double>>> rows;
  const auto run = reader.find_run("synthetic");
  for (const db::TrialSummary& t : reader.trials(run->id, db::TrialOrder::kNumber)) {
    rows.emplace_back(t.number, t.params_hash, t.objective);
  }
  return rows;
}

TEST(Search, ReachesTheKnownOptimum) {
  TempDir dir;
  SyntheticExecutor executor;
  RunConfig config = synthetic_config(300);
  config.stopping.xtol_abs = 1e-5;
  const TuneOutcome outcome = run(dir / "t.db", config, executor);
  EXPECT_EQ(outcome.end, TuneEnd::kFinished);
  ASSERT_TRUE(outcome.best_trial_id);
  const db::Reader reader(dir / "t.db");
  const auto best = reader.trial(*outcome.best_trial_id);
  const evaluator::Weights w = weights_of(best->params, config, "best");
  for (std::size_t i = 0; i < kGoals.size(); ++i) EXPECT_NEAR(w.get(kSituation, kGoals[i]), kTarget[i], 2e-3);
  // the top of the bowl: possession 1 each match, objective 1 / (4 K)
  EXPECT_NEAR(*outcome.best_objective, 1.0 / 8.0, 1e-5);
  // trial 1 is the start point: the default weights, scaled and clamped into the bounds
  const auto first = reader.trial_by_number(outcome.run_id, 1);
  const ParameterSpace space = config.space();
  EXPECT_EQ(weights_of(first->params, config, "first").values(), space.weights(space.start_point()).values());
}

TEST(Search, ReplayAnswersEveryStoredPointFromTheDatabase) {
  TempDir dir;
  const RunConfig config = synthetic_config(40);
  SyntheticExecutor reference;
  run(dir / "reference.db", config, reference);

  SyntheticExecutor first;
  const StopAfter stop(first, 2 * 17);
  const TuneOutcome interrupted = run(dir / "t.db", config, first, &stop);
  EXPECT_EQ(interrupted.end, TuneEnd::kInterrupted);
  EXPECT_EQ(interrupted.trials, 17);

  SyntheticExecutor second;
  const TuneOutcome resumed = run(dir / "t.db", config, second);
  EXPECT_EQ(resumed.end, TuneEnd::kFinished);
  EXPECT_EQ(resumed.replayed, 17);
  // only the new trials and the validations (best, default, start) were played
  EXPECT_EQ(second.played(), 2 * (40 - 17) + 3 * 2);
  EXPECT_EQ(trials_of(dir / "t.db"), trials_of(dir / "reference.db"));

  const db::Reader reader(dir / "t.db");
  const auto events = reader.events(resumed.run_id);
  std::vector<std::string> kinds;
  for (const db::StoredEvent& e : events) kinds.push_back(e.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"started", "interrupted", "resumed", "finished"}));
  EXPECT_EQ(reader.find_run("synthetic")->status, db::RunStatus::kFinished);

  // a finished run is left alone
  SyntheticExecutor third;
  EXPECT_EQ(run(dir / "t.db", config, third).end, TuneEnd::kAlreadyFinished);
  EXPECT_EQ(third.played(), 0);
}

TEST(Search, AChangedStoredPointIsDetected) {
  TempDir dir;
  const RunConfig config = synthetic_config(30);
  SyntheticExecutor first;
  const StopAfter stop(first, 2 * 10);
  run(dir / "t.db", config, first, &stop);
  {
    // one weight of trial 6 off by one unit in the last place
    SQLite::Database database((dir / "t.db").string(), SQLite::OPEN_READWRITE);
    SQLite::Statement select(database,
                             "SELECT p.value FROM trial_params p JOIN trials t ON t.trial_id = p.trial_id "
                             "WHERE t.number = 6 AND p.situation = 'ours_attack' AND p.goal = 'possession'");
    ASSERT_TRUE(select.executeStep());
    const double value = select.getColumn(0).getDouble();
    SQLite::Statement update(database,
                             "UPDATE trial_params SET value = ? WHERE situation = 'ours_attack' AND goal = 'possession' "
                             "AND trial_id = (SELECT trial_id FROM trials WHERE number = 6)");
    update.bind(1, std::nextafter(value, 2.0));
    EXPECT_EQ(update.exec(), 1);
  }
  SyntheticExecutor second;
  try {
    run(dir / "t.db", config, second);
    FAIL() << "a changed point was replayed";
  } catch (const ReplayMismatch& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("trial 6"), std::string::npos) << what;
    EXPECT_NE(what.find("ours_attack.possession"), std::string::npos) << what;
  }
  EXPECT_EQ(second.played(), 0);
  const db::Reader reader(dir / "t.db");
  const auto run_summary = reader.find_run("synthetic");
  EXPECT_EQ(run_summary->status, db::RunStatus::kFailed);
  EXPECT_EQ(run_summary->trial_count, 10);
  EXPECT_EQ(reader.events(run_summary->id).back().kind, "replay_mismatch");
}

TEST(Search, OtherSettingsForAStoredRunAreRefused) {
  TempDir dir;
  SyntheticExecutor executor;
  run(dir / "t.db", synthetic_config(5), executor);
  RunConfig other = synthetic_config(5);
  other.matches = 4;
  other.algorithm = "LN_BOBYQA";
  try {
    run(dir / "t.db", other, executor);
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run 'synthetic' was started with other settings"), std::string::npos) << what;
    EXPECT_NE(what.find("algorithm: stored LN_COBYLA, given LN_BOBYQA"), std::string::npos) << what;
    EXPECT_NE(what.find("objective.matches: stored 2, given 4"), std::string::npos) << what;
  }
}

TEST(Search, StochasticAlgorithmsFollowTheRunSeed) {
  TempDir dir;
  RunConfig config = synthetic_config(25);
  config.algorithm = "GN_ISRES";
  SyntheticExecutor a;
  SyntheticExecutor b;
  SyntheticExecutor c;
  run(dir / "a.db", config, a);
  run(dir / "b.db", config, b);
  config.seed = 2;
  run(dir / "c.db", config, c);
  EXPECT_EQ(trials_of(dir / "a.db"), trials_of(dir / "b.db"));
  EXPECT_NE(trials_of(dir / "a.db"), trials_of(dir / "c.db"));
  // the budget is exact even for a population algorithm
  EXPECT_EQ(trials_of(dir / "a.db").size(), 25u);
}

// Fails chosen matches: a failure followed by success (retried), or two (failed).
class FlakyExecutor : public SyntheticExecutor {
 public:
  std::vector<execution::MatchOutcome> play(const simcore::MatchConfig& config, std::span<const execution::MatchTask> tasks) override {
    ++batch_;
    std::vector<execution::MatchOutcome> outcomes = SyntheticExecutor::play(config, tasks);
    if (batch_ == 2) outcomes[1].failures = {"trial 2 match 2: worker 1 (pid 1) was killed by signal 9 (Killed)"};
    if (batch_ == 3) {
      outcomes[0].failures = {"trial 3 match 1: worker 1 (pid 2) crashed", "trial 3 match 1: worker 1 (pid 3) crashed"};
      outcomes[0].played.reset();
      outcomes[1].played.reset();  // not played after the failure
    }
    return outcomes;
  }

 private:
  int batch_ = 0;
};

TEST(Search, AFailedTrialIsStoredAndTheRunGoesOn) {
  TempDir dir;
  FlakyExecutor executor;
  const TuneOutcome outcome = run(dir / "t.db", synthetic_config(6), executor);
  EXPECT_EQ(outcome.end, TuneEnd::kFinished);
  EXPECT_EQ(outcome.trials, 6);
  EXPECT_EQ(outcome.failed, 1);
  const db::Reader reader(dir / "t.db");
  const auto trials = reader.trials(outcome.run_id, db::TrialOrder::kNumber);
  EXPECT_EQ(trials[1].status, db::TrialStatus::kOk);
  EXPECT_EQ(trials[1].match_count, 2);
  EXPECT_EQ(trials[2].status, db::TrialStatus::kFailed);
  EXPECT_FALSE(trials[2].objective.has_value());
  EXPECT_EQ(trials[2].failure_reason, "trial 3 match 1: worker 1 (pid 3) crashed (after 2 attempts)");
  for (int i : {3, 4, 5}) EXPECT_EQ(trials[i].status, db::TrialStatus::kOk);
  int retried = 0;
  int not_retried = 0;
  int trial_failed = 0;
  for (const db::StoredEvent& event : reader.events(outcome.run_id)) {
    const nlohmann::json detail = nlohmann::json::parse(event.detail_json);
    if (event.kind == "worker_failed") (detail["retried"].get<bool>() ? retried : not_retried)++;
    if (event.kind == "trial_failed") {
      ++trial_failed;
      EXPECT_EQ(detail["trial"], 3);
    }
  }
  EXPECT_EQ(retried, 2);  // trial 2's match, and trial 3's first attempt
  EXPECT_EQ(not_retried, 1);
  EXPECT_EQ(trial_failed, 1);
  EXPECT_EQ(failed_trial_value(std::nullopt), -1);
  EXPECT_EQ(failed_trial_value(0.25), -0.75);
}

TEST(Search, ValidatesBestAndDefaultOnHeldOutSeeds) {
  TempDir dir;
  SyntheticExecutor executor;
  RunConfig config = synthetic_config(8);
  config.validation_matches = 4;
  const TuneOutcome outcome = run(dir / "t.db", config, executor);
  // the run started from other weights than the defaults: those are validated too
  ASSERT_EQ(outcome.validations.size(), 3u);
  const db::Reader reader(dir / "t.db");
  const auto validations = reader.validations(outcome.run_id);
  ASSERT_EQ(validations.size(), 3u);
  EXPECT_EQ(validations[0].label, "best");
  EXPECT_EQ(validations[0].trial_id, outcome.best_trial_id);
  EXPECT_EQ(validations[1].label, "default");
  EXPECT_EQ(evaluator::Weights::from_json(nlohmann::json::parse(validations[1].weights_json), "default"),
            evaluator::Weights::defaults());
  EXPECT_EQ(validations[2].label, "start");
  EXPECT_EQ(evaluator::Weights::from_json(nlohmann::json::parse(validations[2].weights_json), "start"), config.start);
  const std::vector<std::uint64_t> training = config.training_seeds();
  for (const db::StoredValidation& v : validations) {
    EXPECT_EQ(v.matches.size(), 4u);
    for (const db::MatchRow& m : v.matches) {
      EXPECT_EQ(std::find(training.begin(), training.end(), m.seed), training.end());
    }
  }
}

}  // namespace
}  // namespace teamtune::tuner
