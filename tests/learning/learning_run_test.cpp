// Learning runs in a real database file: what train_and_store and evaluate_and_store
// store, what they refuse before training, and a run that fails.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/files.h"
#include "db/reader.h"
#include "learning/learning_run.h"
#include "tests/db/temp_dir.h"

namespace teamtune::learning {
namespace {

constexpr int kEpisodes = 40;

// The message of the std::invalid_argument `action` throws ("" if it throws nothing).
template <class F>
std::string refusal(F&& action) {
  try {
    action();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

class LearningRunTest : public ::testing::Test {
 protected:
  TrainOptions train_options(const std::string& output) const {
    TrainOptions options;
    options.episodes = kEpisodes;
    options.seed = 2;
    options.output = (dir_ / output).string();
    return options;
  }
  EvaluateOptions evaluate_options(double noise) const {
    EvaluateOptions options;
    options.policy_path = (dir_ / "p.json").string();
    options.episodes = 10;
    options.noise = noise;
    return options;
  }

  db::testing::TempDir dir_;
  std::filesystem::path database_ = dir_ / "learning.db";
};

TEST_F(LearningRunTest, TrainingStoresTheRunAndEveryEpisodeAndTrainsAsWithoutADatabase) {
  std::vector<int> seen;
  const TrainSummary stored =
      train_and_store(train_options("p.json"), database_, [&seen](const EpisodeRecord& r) { seen.push_back(r.episode); });
  EXPECT_EQ(stored.database_run, "approach-seed2-episodes40-noise0.00");
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(kEpisodes));
  for (int i = 0; i < kEpisodes; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
  EXPECT_EQ(stored.last_episodes.episodes, kEpisodes / 10);
  EXPECT_LE(stored.nodes, stored.max_nodes);

  const db::Reader reader(database_);
  const std::vector<db::LearningRunSummary> runs = reader.learning_runs();
  ASSERT_EQ(runs.size(), 1U);
  EXPECT_EQ(runs[0].name, stored.database_run);
  EXPECT_EQ(runs[0].algorithm, "reinforce-gng");
  EXPECT_EQ(runs[0].seed, 2U);
  EXPECT_EQ(runs[0].status, db::RunStatus::kFinished);
  EXPECT_EQ(runs[0].train_episodes, kEpisodes);
  const std::vector<db::LearningEpisode> episodes = reader.learning_episodes(runs[0].id);
  ASSERT_EQ(episodes.size(), static_cast<std::size_t>(kEpisodes));
  for (int i = 0; i < kEpisodes; ++i) {
    const db::LearningEpisode& episode = episodes[static_cast<std::size_t>(i)];
    EXPECT_EQ(episode.phase, db::EpisodePhase::kTrain);
    EXPECT_EQ(episode.number, i + 1);
    EXPECT_EQ(episode.trained_episodes, i);
    EXPECT_EQ(episode.success, episode.time_to_kick.has_value());
    EXPECT_TRUE(nlohmann::json::parse(episode.stats_json).contains("nodes"));
  }

  // the database changes nothing but the run's name in the policy
  const TrainSummary alone = train_and_store(train_options("alone.json"), std::nullopt);
  EXPECT_EQ(alone.database_run, "");
  EXPECT_EQ(alone.last_episodes.to_json(), stored.last_episodes.to_json());
  nlohmann::json policy = base::read_json_file(dir_ / "p.json", "the policy");
  EXPECT_EQ(policy["training"]["database_run"], stored.database_run);
  policy["training"].erase("database_run");
  nlohmann::json unstored = base::read_json_file(dir_ / "alone.json", "the policy");
  unstored["training"].erase("database_run");
  EXPECT_EQ(policy, unstored);
}

TEST_F(LearningRunTest, ATakenNameIsRefusedBeforeTraining) {
  train_and_store(train_options("p.json"), database_);
  TrainOptions again = train_options("again.json");
  int episodes = 0;
  EXPECT_EQ(refusal([&] { train_and_store(again, database_, [&episodes](const EpisodeRecord&) { ++episodes; }); }),
            database_.string() +
                ": learning run 'approach-seed2-episodes40-noise0.00' is already stored; give this run another "
                "--run-name");
  EXPECT_EQ(episodes, 0);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "again.json"));
  again.run_name = "second";
  EXPECT_EQ(train_and_store(again, database_).database_run, "second");
  EXPECT_EQ(db::Reader(database_).learning_runs().size(), 2U);
}

TEST_F(LearningRunTest, ARunWhoseTrainingThrowsIsMarkedFailed) {
  const auto stop = [](const EpisodeRecord& record) {
    if (record.episode == 5) throw std::runtime_error("stopped");
  };
  EXPECT_THROW(train_and_store(train_options("p.json"), database_, stop), std::runtime_error);
  const std::vector<db::LearningRunSummary> runs = db::Reader(database_).learning_runs();
  ASSERT_EQ(runs.size(), 1U);
  EXPECT_EQ(runs[0].status, db::RunStatus::kFailed);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "p.json"));
}

TEST_F(LearningRunTest, EvaluationsAreStoredWithTheRunNumberedAfterTheEarlierOnes) {
  train_and_store(train_options("p.json"), database_);
  const EvaluationResult exact = evaluate_and_store(evaluate_options(0), database_);
  ASSERT_TRUE(exact.learned && exact.policy);
  EXPECT_EQ(exact.learned->episodes, 10);
  EXPECT_EQ(exact.hand_coded.episodes, 10);
  EXPECT_EQ(exact.policy->training_episodes, kEpisodes);
  EXPECT_EQ(exact.policy->training_seed, 2U);
  evaluate_and_store(evaluate_options(1), database_);

  const db::Reader reader(database_);
  const db::LearningRunSummary run = reader.learning_runs().at(0);
  EXPECT_EQ(run.eval_episodes, 20);
  int number = 0;
  for (const db::LearningEpisode& episode : reader.learning_episodes(run.id)) {
    if (episode.phase != db::EpisodePhase::kEval) continue;
    ++number;
    EXPECT_EQ(episode.number, number);
    EXPECT_EQ(episode.trained_episodes, kEpisodes);
    EXPECT_EQ(episode.noise, number <= 10 ? 0.0 : 1.0);
    EXPECT_FALSE(nlohmann::json::parse(episode.stats_json).contains("nodes"));
  }
  EXPECT_EQ(number, 20);
}

TEST_F(LearningRunTest, BadInputNamesTheFlagOrTheFile) {
  TrainOptions noisy = train_options("p.json");
  noisy.noise = -1;
  EXPECT_EQ(refusal([&] { train_and_store(noisy, database_); }), "--noise = -1: must be >= 0");
  EXPECT_FALSE(std::filesystem::exists(database_));

  EvaluateOptions hand_coded_only = evaluate_options(0);
  hand_coded_only.policy_path.clear();
  EXPECT_EQ(refusal([&] { evaluate_and_store(hand_coded_only, database_); }),
            "--db: needs --policy (the episodes are stored with its learning run)");
  train_and_store(train_options("p.json"), std::nullopt);
  EXPECT_EQ(refusal([&] { evaluate_and_store(evaluate_options(0), database_); }),
            (dir_ / "p.json").string() + ": training.database_run is missing: the policy was trained without --db");
  EXPECT_FALSE(std::filesystem::exists(database_));
}

}  // namespace
}  // namespace teamtune::learning
