// Same seed, same learning run, bit for bit; the policy file keeps every bit of it.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "learning/approach_learning.h"
#include "learning/plot.h"
#include "learning/policy_file.h"

namespace teamtune::learning {
namespace {

constexpr int kEpisodes = 300;

bool same_records(const std::vector<EpisodeRecord>& a, const std::vector<EpisodeRecord>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].outcome != b[i].outcome || a[i].seconds != b[i].seconds || a[i].cost != b[i].cost ||
        a[i].kick_error != b[i].kick_error || a[i].decisions != b[i].decisions || a[i].nodes != b[i].nodes ||
        a[i].seed != b[i].seed) {
      return false;
    }
  }
  return true;
}

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "/learning_" + name; }

TEST(LearningDeterminismTest, SameSeedGivesABitIdenticalLearningRun) {
  ApproachTaskConfig task;
  task.noise.level = 1;  // noise streams too
  const ApproachLearnerConfig learner;
  const TrainingRun a = train_approach(task, learner, 17, kEpisodes);
  const TrainingRun b = train_approach(task, learner, 17, kEpisodes);
  EXPECT_EQ(policy_to_json(a.policy).dump(), policy_to_json(b.policy).dump());
  EXPECT_TRUE(same_records(a.episodes, b.episodes));
  EXPECT_GT(a.policy.network.network().size(), 2);  // it did grow

  const TrainingRun other = train_approach(task, learner, 18, kEpisodes);
  EXPECT_NE(policy_to_json(a.policy).dump(), policy_to_json(other.policy).dump());
}

TEST(LearningDeterminismTest, TrainingEpisodesDoNotDependOnTheEpisodesBefore) {
  const ApproachTaskConfig task;
  const ApproachLearnerConfig learner;
  const TrainingRun longer = train_approach(task, learner, 3, 40);
  const TrainingRun shorter = train_approach(task, learner, 3, 20);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(longer.episodes[i].seed, shorter.episodes[i].seed);
  // held out: evaluation starts are not training starts
  const Controller straight = [](const Observation&) { return 0.0; };
  const std::vector<EpisodeRecord> held_out = evaluate_controller(task, straight, 3, 40);
  for (int i = 0; i < 40; ++i) EXPECT_NE(held_out[i].seed, longer.episodes[i].seed);
}

TEST(LearningDeterminismTest, PolicyFileRoundTripsEveryBit) {
  const ApproachTaskConfig task;
  const TrainingRun run = train_approach(task, ApproachLearnerConfig{}, 5, kEpisodes);
  const std::string path = temp_path("policy.json");
  write_policy_file(path, run.policy);
  const ApproachPolicy back = read_policy_file(path);
  EXPECT_EQ(policy_to_json(back).dump(), policy_to_json(run.policy).dump());
  EXPECT_EQ(back.network.network().positions(), run.policy.network.network().positions());
  EXPECT_EQ(back.network.network().all_outputs(), run.policy.network.network().all_outputs());
  EXPECT_TRUE(same_records(evaluate_controller(task, back.greedy(), 9, 100),
                           evaluate_controller(task, run.policy.greedy(), 9, 100)));
  std::remove(path.c_str());
}

TEST(LearningDeterminismTest, PolicyFileErrorsNameTheFieldAtFault) {
  const TrainingRun run = train_approach(ApproachTaskConfig{}, ApproachLearnerConfig{}, 5, 20);
  const nlohmann::json good = policy_to_json(run.policy);
  auto error_of = [](const nlohmann::json& document) {
    try {
      policy_from_json(document, "p.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(good), "no error");
  nlohmann::json newer = good;
  newer["version"] = 2;
  EXPECT_EQ(error_of(newer), "p.json: version = 2: this teamtune reads version 1");
  nlohmann::json other = good;
  other["format"] = "teamtune-match-record";
  EXPECT_EQ(error_of(other), "p.json: format = \"teamtune-match-record\": must be \"teamtune-approach-policy\"");
  nlohmann::json short_position = good;
  short_position["network"]["nodes"][1]["position"] = {0.1, 0.2};
  EXPECT_EQ(error_of(short_position),
            "p.json: network.nodes[1].position = [0.1,0.2]: must be an array of 5 numbers");
  nlohmann::json bad_edge = good;
  bad_edge["network"]["edges"][0] = {0, 100000, 1};
  EXPECT_NE(error_of(bad_edge).find("p.json: network: growing neural gas: invalid edge 0-100000"), std::string::npos);
  nlohmann::json bad_task = good;
  bad_task["task"]["kick_angle"] = -5;
  EXPECT_EQ(error_of(bad_task), "p.json: task.kick_angle = -5: must be positive");
  std::ofstream(temp_path("broken.json")) << "{\"format\": ";
  EXPECT_THROW(read_policy_file(temp_path("broken.json")), std::invalid_argument);
  EXPECT_THROW(read_policy_file(temp_path("missing.json")), std::invalid_argument);
}

TEST(LearningDeterminismTest, PicturesAreWrittenAsPng) {
  const ApproachTaskConfig task;
  const TrainingRun run = train_approach(task, ApproachLearnerConfig{}, 5, 50);
  const std::string curve = temp_path("curve.png");
  const std::string trajectories = temp_path("trajectories.png");
  plot_learning_curve(curve, run.episodes, 10, "test");
  plot_trajectories(trajectories, task, figure_panels(task, run.policy.greedy(), "learned"));
  for (const std::string& path : {curve, trajectories}) {
    std::ifstream in(path, std::ios::binary);
    char signature[8] = {};
    in.read(signature, 8);
    EXPECT_EQ(std::string(signature + 1, 3), "PNG") << path;
    std::remove(path.c_str());
  }
  EXPECT_THROW(plot_learning_curve("/nonexistent-directory/curve.png", run.episodes, 10, "test"),
               std::invalid_argument);
}

}  // namespace
}  // namespace teamtune::learning
