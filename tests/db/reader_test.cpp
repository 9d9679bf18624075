// The reader and the SQL views: orders, top-K, best so far, weights, run summaries, the
// consistency check — and that reading never changes the database file.
#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "db/reader.h"
#include "db/writer.h"
#include "tests/db/sample_records.h"
#include "tests/db/temp_dir.h"

namespace teamtune::db {
namespace {

using testing::file_bytes;
using testing::TempDir;

// A run whose objectives are chosen: ties, a failed trial, a late best.
class ReaderTest : public ::testing::Test {
 protected:
  // by trial number; trial kFailed fails, so its -1 is never stored
  static constexpr double kObjectives[] = {0.5, 1.25, 0.5, -1, 2, 1.25, 0};
  static constexpr int kFailed = 4;

  void SetUp() override {
    Writer writer(file_);
    run_id_ = writer.create_or_find_run(sample::run("chosen", 4)).id;
    for (int number = 1; number <= 7; ++number) {
      TrialRecord trial = sample::trial(number, 4);
      trial.objective = kObjectives[number - 1];
      if (number == kFailed) {
        trial.status = TrialStatus::kFailed;
        trial.objective.reset();
        trial.standard_error.reset();
        trial.failure_reason = "timeout";
        trial.matches.resize(1);
      }
      trial_ids_.push_back(writer.record_trial(run_id_, trial));
    }
    writer.create_or_find_run(sample::run("empty", 2));
  }

  static std::vector<int> numbers(const std::vector<TrialSummary>& trials) {
    std::vector<int> result;
    for (const TrialSummary& trial : trials) result.push_back(trial.number);
    return result;
  }

  TempDir dir_;
  std::filesystem::path file_ = dir_ / "r.db";
  std::int64_t run_id_ = 0;
  std::vector<std::int64_t> trial_ids_;
};

TEST_F(ReaderTest, TrialsByObjectiveAreBestFirstTiesByNumberFailedLast) {
  const Reader reader(file_);
  EXPECT_EQ(numbers(reader.trials(run_id_)), (std::vector<int>{5, 2, 6, 1, 3, 7, 4}));
  EXPECT_EQ(numbers(reader.trials(run_id_, TrialOrder::kObjective, 3)), (std::vector<int>{5, 2, 6}));
  EXPECT_EQ(numbers(reader.trials(run_id_, TrialOrder::kNumber)), (std::vector<int>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(numbers(reader.trials(run_id_, TrialOrder::kNumber, 2)), (std::vector<int>{1, 2}));
  EXPECT_EQ(numbers(reader.trials(run_id_, TrialOrder::kObjective, 100)).size(), 7U);
  try {
    reader.trials(run_id_, TrialOrder::kObjective, 0);
    ADD_FAILURE() << "a limit of 0 was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_EQ(std::string(error.what()), file_.string() + ": limit = 0: must be >= 1");
  }
  EXPECT_TRUE(reader.trials(12345).empty());
}

TEST_F(ReaderTest, TrialSummariesCountTheirMatches) {
  const Reader reader(file_);
  for (const TrialSummary& trial : reader.trials(run_id_)) {
    const TrialRecord expected = sample::trial(trial.number, 4);
    int wins = 0;
    int draws = 0;
    int goals_for = 0;
    const std::size_t played = trial.number == kFailed ? 1 : 4;
    for (std::size_t i = 0; i < played; ++i) {
      const MatchRow& match = expected.matches[i];
      wins += match.goals_for > match.goals_against ? 1 : 0;
      draws += match.goals_for == match.goals_against ? 1 : 0;
      goals_for += match.goals_for;
    }
    EXPECT_EQ(trial.match_count, static_cast<int>(played));
    EXPECT_EQ(trial.wins, wins);
    EXPECT_EQ(trial.draws, draws);
    EXPECT_EQ(trial.losses, static_cast<int>(played) - wins - draws);
    EXPECT_EQ(trial.goals_for, goals_for);
  }
}

TEST_F(ReaderTest, RunsSummariseTheirTrials) {
  const Reader reader(file_);
  const auto runs = reader.runs();
  ASSERT_EQ(runs.size(), 2U);
  EXPECT_EQ(runs[0].name, "chosen");
  EXPECT_EQ(runs[0].algorithm, "LN_SBPLX");
  EXPECT_EQ(runs[0].seed, 42U);
  EXPECT_EQ(runs[0].trial_count, 7);
  EXPECT_EQ(runs[0].failed_count, 1);
  EXPECT_EQ(runs[0].best_number, 5);
  EXPECT_EQ(runs[0].best_trial_id, trial_ids_[4]);
  EXPECT_EQ(runs[0].best_objective, 2.0);
  EXPECT_TRUE(runs[0].last_trial_at);
  EXPECT_EQ(runs[0].status, RunStatus::kRunning);
  EXPECT_EQ(runs[1].name, "empty");
  EXPECT_EQ(runs[1].trial_count, 0);
  EXPECT_FALSE(runs[1].best_objective);
  EXPECT_FALSE(runs[1].last_trial_at);

  const auto detail = reader.run_detail(run_id_);
  ASSERT_TRUE(detail);
  EXPECT_EQ(detail->seeds, (std::vector<std::uint64_t>{1000, 1001}));
  EXPECT_EQ(nlohmann::json::parse(detail->config_json)["matches"], 4);
  EXPECT_FALSE(reader.run_detail(999));
}

TEST_F(ReaderTest, RunsAreFoundByNameThenById) {
  {
    Writer writer(file_);
    writer.create_or_find_run(sample::run("1", 2));  // a run named like run 1's id
  }
  const Reader reader(file_);
  EXPECT_EQ(reader.find_run("chosen")->id, run_id_);
  EXPECT_EQ(reader.find_run("2")->name, "empty");
  EXPECT_EQ(reader.find_run("1")->name, "1");
  EXPECT_FALSE(reader.find_run("nobody"));
  EXPECT_FALSE(reader.find_run("2x"));
  EXPECT_FALSE(reader.find_run("77"));
  EXPECT_EQ(reader.existing_run("2").name, "empty");
  try {
    (void)reader.existing_run("nobody");
    ADD_FAILURE() << "no run 'nobody', yet found";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), file_.string() + ": no run named or numbered 'nobody'");
  }
}

TEST_F(ReaderTest, BestSoFarIsTheRunningMaximum) {
  const auto curve = Reader(file_).best_so_far(run_id_);
  ASSERT_EQ(curve.size(), 7U);
  const std::vector<double> best{0.5, 1.25, 1.25, 1.25, 2, 2, 2};
  for (std::size_t i = 0; i < curve.size(); ++i) {
    EXPECT_EQ(curve[i].number, static_cast<int>(i + 1));
    EXPECT_EQ(curve[i].best_objective, best[i]) << i;
  }
  EXPECT_FALSE(curve[kFailed - 1].objective);
}

TEST_F(ReaderTest, OneTrialComesWithItsWeightsAndMatches) {
  const Reader reader(file_);
  const auto trial = reader.trial(trial_ids_[1]);
  ASSERT_TRUE(trial);
  EXPECT_EQ(trial->summary.number, 2);
  EXPECT_EQ(trial->run_name, "chosen");
  EXPECT_EQ(trial->params.size(), 12U);
  EXPECT_EQ(trial->matches.size(), 4U);
  EXPECT_EQ(reader.weights(trial_ids_[1]).size(), 12U);
  const auto by_number = reader.trial_by_number(run_id_, 2);
  ASSERT_TRUE(by_number);
  EXPECT_EQ(by_number->summary.id, trial_ids_[1]);
  EXPECT_FALSE(reader.trial(999));
  EXPECT_FALSE(reader.trial_by_number(run_id_, 8));
}

TEST_F(ReaderTest, TheViewsAnswerTheCommonQuestions) {
  SQLite::Database raw(file_.string(), SQLite::OPEN_READONLY);
  // best trial per run
  SQLite::Statement best(raw, "SELECT run_name, number, objective FROM best_trial_per_run");
  ASSERT_TRUE(best.executeStep());
  EXPECT_EQ(best.getColumn(0).getString(), "chosen");
  EXPECT_EQ(best.getColumn(1).getInt(), 5);
  EXPECT_EQ(best.getColumn(2).getDouble(), 2.0);
  EXPECT_FALSE(best.executeStep());  // the empty run has no best trial
  // best-so-far curve
  EXPECT_EQ(raw.execAndGet("SELECT group_concat(best_objective, ' ') FROM "
                           "(SELECT best_objective FROM best_so_far WHERE run_id = 1 ORDER BY number)")
                .getString(),
            "0.5 1.25 1.25 1.25 2.0 2.0 2.0");
  // weights as a situation x goal table
  const auto weights = sample::params(3);
  SQLite::Statement matrix(raw, "SELECT situation, weights FROM trial_weight_matrix WHERE trial_id = ? ORDER BY situation");
  matrix.bind(1, trial_ids_[2]);
  int rows = 0;
  while (matrix.executeStep()) {
    ++rows;
    const auto object = nlohmann::json::parse(matrix.getColumn(1).getString());
    EXPECT_EQ(object.size(), 4U);
    for (const TrialParam& param : weights) {
      if (param.situation == matrix.getColumn(0).getString()) {
        EXPECT_EQ(object[param.goal].get<double>(), param.value);  // exactly
      }
    }
  }
  EXPECT_EQ(rows, 3);
  EXPECT_EQ(raw.execAndGet("SELECT count(*) FROM trial_weights WHERE run_name = 'chosen' AND number = 3").getInt(), 12);
  // match stats per trial agree with the reader
  const Reader reader(file_);
  for (const TrialSummary& trial : reader.trials(run_id_)) {
    SQLite::Statement stats(raw, "SELECT matches, wins, draws, losses, goals_for, goals_against FROM trial_match_stats "
                                 "WHERE trial_id = ?");
    stats.bind(1, trial.id);
    ASSERT_TRUE(stats.executeStep());
    EXPECT_EQ(stats.getColumn(0).getInt(), trial.match_count);
    EXPECT_EQ(stats.getColumn(1).getInt(), trial.wins);
    EXPECT_EQ(stats.getColumn(2).getInt(), trial.draws);
    EXPECT_EQ(stats.getColumn(3).getInt(), trial.losses);
    EXPECT_EQ(stats.getColumn(4).getInt(), trial.goals_for);
    EXPECT_EQ(stats.getColumn(5).getInt(), trial.goals_against);
  }
  // one line per run
  EXPECT_EQ(raw.execAndGet("SELECT trials || '/' || failed_trials || '/' || best_number FROM run_overview "
                           "WHERE name = 'chosen'")
                .getString(),
            "7/1/5");
}

TEST_F(ReaderTest, TopKReadsAnIndexNotTheMatches) {
  SQLite::Database raw(file_.string(), SQLite::OPEN_READONLY);
  SQLite::Statement plan(raw, "EXPLAIN QUERY PLAN SELECT trial_id FROM trials WHERE run_id = 1 "
                              "ORDER BY objective DESC, number LIMIT 10");
  std::string details;
  while (plan.executeStep()) details += plan.getColumn(3).getString() + "; ";
  EXPECT_NE(details.find("trials_by_objective"), std::string::npos) << details;
  EXPECT_EQ(details.find("TEMP B-TREE"), std::string::npos) << details;
}

TEST_F(ReaderTest, CheckFindsAnIncompleteTrial) {
  EXPECT_TRUE(Reader(file_).check().ok());
  {
    SQLite::Database raw(file_.string(), SQLite::OPEN_READWRITE);
    raw.exec("DELETE FROM matches WHERE trial_id = " + std::to_string(trial_ids_[2]) + " AND position = 2");
  }
  const CheckReport report = Reader(file_).check();
  EXPECT_FALSE(report.ok());
  EXPECT_TRUE(report.integrity_errors.empty());
  EXPECT_EQ(report.incomplete_trials, std::vector<std::int64_t>{trial_ids_[2]});
}

TEST_F(ReaderTest, CheckFindsABlockWithMissingMatchesOrWithoutItsRow) {
  const std::int64_t raced = trial_ids_[4];
  {
    Writer writer(file_);
    writer.record_block(raced, sample::block(5, BlockKind::kTraining, 1, 4));
    writer.record_block(raced, sample::block(5, BlockKind::kFinal, 0, 3));
    writer.record_block(trial_ids_[1], sample::block(2, BlockKind::kFinal, 0, 3));
  }
  // the failed trial's matches have no block row, and that is no fault
  EXPECT_TRUE(Reader(file_).check().ok());
  {
    SQLite::Database raw(file_.string(), SQLite::OPEN_READWRITE);
    raw.exec("DELETE FROM matches WHERE trial_id = " + std::to_string(raced) +
             " AND block_kind = 'final' AND block = 0 AND position = 2");
  }
  CheckReport report = Reader(file_).check();
  EXPECT_FALSE(report.ok());
  EXPECT_TRUE(report.integrity_errors.empty());
  EXPECT_TRUE(report.incomplete_trials.empty());  // its own matches are all there
  ASSERT_EQ(report.incomplete_blocks.size(), 1U);
  EXPECT_EQ(report.incomplete_blocks[0].trial_id, raced);
  EXPECT_EQ(report.incomplete_blocks[0].kind, BlockKind::kFinal);
  EXPECT_EQ(report.incomplete_blocks[0].block, 0);
  EXPECT_EQ(report.incomplete_blocks[0].stored_matches, 2);
  EXPECT_EQ(report.incomplete_blocks[0].match_count, 3);

  // a block's row gone, its matches left; and an ok trial without its training block 0 row
  {
    SQLite::Database raw(file_.string(), SQLite::OPEN_READWRITE);
    raw.exec("DELETE FROM trial_blocks WHERE trial_id = " + std::to_string(raced) +
             " AND kind = 'training' AND block = 1");
    raw.exec("DELETE FROM trial_blocks WHERE trial_id = " + std::to_string(trial_ids_[0]));
  }
  report = Reader(file_).check();
  ASSERT_EQ(report.incomplete_blocks.size(), 3U);
  EXPECT_EQ(report.incomplete_blocks[0].trial_id, trial_ids_[0]);
  EXPECT_EQ(report.incomplete_blocks[0].kind, BlockKind::kTraining);
  EXPECT_EQ(report.incomplete_blocks[0].block, 0);
  EXPECT_EQ(report.incomplete_blocks[0].stored_matches, 4);
  EXPECT_FALSE(report.incomplete_blocks[0].match_count);
  // training before final within a trial
  EXPECT_EQ(report.incomplete_blocks[1].trial_id, raced);
  EXPECT_EQ(report.incomplete_blocks[1].kind, BlockKind::kTraining);
  EXPECT_EQ(report.incomplete_blocks[1].block, 1);
  EXPECT_EQ(report.incomplete_blocks[1].stored_matches, 4);
  EXPECT_FALSE(report.incomplete_blocks[1].match_count);
  EXPECT_EQ(report.incomplete_blocks[2].kind, BlockKind::kFinal);
  EXPECT_TRUE(report.incomplete_trials.empty());
}

TEST_F(ReaderTest, TheTrialsOwnMatchesAreOnlyThoseOfTrainingBlockZero) {
  const std::int64_t raced = trial_ids_[1];
  {
    Writer writer(file_);
    writer.record_block(raced, sample::block(2, BlockKind::kTraining, 1, 4));
    writer.record_block(raced, sample::block(2, BlockKind::kFinal, 0, 4));
  }
  const Reader reader(file_);
  const auto trial = reader.trial(raced);
  ASSERT_TRUE(trial);
  const TrialRecord own = sample::trial(2, 4);
  ASSERT_EQ(trial->matches.size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(trial->matches[i].state_hash, own.matches[i].state_hash);
  EXPECT_EQ(reader.trial_by_number(run_id_, 2)->matches.size(), 4U);
  // the listing counts the same matches as before the blocks, and the blocks
  const auto listed = reader.trials(run_id_, TrialOrder::kNumber);
  EXPECT_EQ(listed[1].wins + listed[1].draws + listed[1].losses, 4);
  EXPECT_EQ(listed[1].training_blocks, 2);
  EXPECT_EQ(listed[1].final_blocks, 1);
  EXPECT_EQ(listed[0].training_blocks, 1);
  EXPECT_EQ(listed[kFailed - 1].training_blocks, 0);  // a failed trial has none
  EXPECT_EQ(listed[kFailed - 1].final_blocks, 0);
  EXPECT_EQ(numbers(reader.trials(run_id_)), (std::vector<int>{5, 2, 6, 1, 3, 7, 4}));  // the order is the objective's
}

// One read of a run's weights gives what weights() gives trial by trial, and nothing of
// another run's trials.
TEST_F(ReaderTest, ARunsWeightsInOneReadAreEachTrialsWeights) {
  {
    Writer writer(file_);
    const std::int64_t other = writer.create_or_find_run(sample::run("other", 4)).id;
    writer.record_trial(other, sample::trial(1, 4));
  }
  const Reader reader(file_);
  std::map<std::int64_t, std::vector<TrialParam>> visited;
  reader.visit_run_weights(run_id_, [&](std::int64_t trial, std::string_view situation, std::string_view goal, double value) {
    visited[trial].push_back({std::string(situation), std::string(goal), value});
  });
  ASSERT_EQ(visited.size(), trial_ids_.size());
  for (const std::int64_t trial : trial_ids_) {
    std::vector<TrialParam> one_read = visited[trial];
    const auto order = [](const TrialParam& a, const TrialParam& b) {
      return std::tie(a.situation, a.goal) < std::tie(b.situation, b.goal);
    };
    std::sort(one_read.begin(), one_read.end(), order);
    const std::vector<TrialParam> each = reader.weights(trial);
    ASSERT_EQ(one_read.size(), each.size()) << "trial " << trial;
    for (std::size_t i = 0; i < each.size(); ++i) {
      EXPECT_EQ(one_read[i].situation, each[i].situation);
      EXPECT_EQ(one_read[i].goal, each[i].goal);
      EXPECT_EQ(one_read[i].value, each[i].value);
    }
  }
  int empty = 0;
  reader.visit_run_weights(reader.find_run("empty")->id, [&](std::int64_t, std::string_view, std::string_view, double) { ++empty; });
  EXPECT_EQ(empty, 0);
}

// A run's version changes with every kind of write to the run, and with none to another.
TEST_F(ReaderTest, ARunsVersionChangesWithEveryWriteToIt) {
  const auto version = [this] { return Reader(file_).run_version(run_id_); };
  EXPECT_FALSE(Reader(file_).run_version(999));
  std::vector<std::string> seen{*version()};
  const auto changed = [&](const char* what) {
    const std::string now = *version();
    for (const std::string& before : seen) EXPECT_NE(now, before) << what;
    seen.push_back(now);
  };
  Writer writer(file_);
  const std::int64_t other = writer.create_or_find_run(sample::run("other", 4)).id;
  writer.record_trial(other, sample::trial(1, 4));
  writer.record_event(other, "started");
  EXPECT_EQ(*version(), seen.back()) << "a write to another run";
  writer.record_trial(run_id_, sample::trial(8, 4));
  changed("a trial");
  writer.record_block(trial_ids_[1], sample::block(2, BlockKind::kFinal, 0, 3));
  changed("a block");
  writer.record_event(run_id_, "interrupted");
  changed("an event");
  writer.set_chosen_trial(run_id_, trial_ids_[1]);
  changed("the final race's choice");
  writer.set_run_status(run_id_, RunStatus::kFinished);
  changed("the status");
  writer.set_run_config(run_id_, "{\"changed\": true}");
  changed("the config");
}

TEST_F(ReaderTest, ReadingNeverChangesTheFile) {
  const std::string before = file_bytes(file_);
  {
    const Reader reader(file_);
    reader.runs();
    reader.trials(run_id_);
    reader.trial(trial_ids_[0]);
    reader.blocks(trial_ids_[0], true);
    reader.best_so_far(run_id_);
    reader.events(run_id_);
    reader.validations(run_id_);
    reader.learning_runs();
    EXPECT_TRUE(reader.check().ok());
  }
  EXPECT_TRUE(file_bytes(file_) == before);
}

}  // namespace
}  // namespace teamtune::db
