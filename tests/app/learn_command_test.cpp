// teamtune learn approach / evaluate, run as the real binary.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "db/reader.h"
#include "tests/app/cli.h"

namespace teamtune::app::testing {
namespace {

class LearnCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = std::filesystem::path(::testing::TempDir()) /
                 ("teamtune_learn_" + std::to_string(::getpid()) + "_" +
                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(directory_);
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }
  std::string path(const std::string& name) const { return (directory_ / name).string(); }

  std::filesystem::path directory_;
};

bool is_png(const std::string& path) {
  const std::string bytes = read_file(path);
  return bytes.size() > 8 && bytes.substr(1, 3) == "PNG";
}

TEST_F(LearnCommandTest, ApproachWritesAPolicyAndACurveAndTheSameSeedTheSamePolicy) {
  const CommandOutput first =
      teamtune("learn approach --episodes 200 --seed 3 -o " + path("a.json") + " --curve " + path("curve.png"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("trained 200 episodes"), std::string::npos) << first.out;
  EXPECT_TRUE(is_png(path("curve.png")));
  const nlohmann::json policy = nlohmann::json::parse(read_file(path("a.json")));
  EXPECT_EQ(policy["format"], "teamtune-approach-policy");
  EXPECT_EQ(policy["version"], 1);
  EXPECT_EQ(policy["training"]["seed"], 3);
  EXPECT_EQ(policy["training"]["episodes"], 200);
  EXPECT_LE(policy["network"]["nodes"].size(), policy["learner"]["reinforce"]["gng"]["max_nodes"].get<std::size_t>());

  const CommandOutput second = teamtune("learn approach --episodes 200 --seed 3 -o " + path("b.json") + " --json");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(read_file(path("a.json")), read_file(path("b.json")));
  const nlohmann::json summary = nlohmann::json::parse(second.out);
  EXPECT_EQ(summary["episodes"], 200);
  EXPECT_TRUE(summary["last_episodes"].contains("success_rate"));
}

TEST_F(LearnCommandTest, EvaluateComparesWithTheHandCodedControllerAndDrawsTrajectories) {
  ASSERT_EQ(teamtune("learn approach --episodes 300 --seed 1 -o " + path("p.json")).exit_code, 0);
  const CommandOutput result = teamtune("learn evaluate --policy " + path("p.json") +
                                        " --episodes 50 --noise 1 --json --plot " + path("trajectories.png"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["episodes"], 50);
  EXPECT_EQ(json["noise"], 1.0);
  for (const char* controller : {"learned", "hand_coded"}) {
    EXPECT_EQ(json[controller]["episodes"], 50) << controller;
    EXPECT_GE(json[controller]["success_rate"].get<double>(), 0.0);
  }
  EXPECT_LE(json["nodes"].get<int>(), json["max_nodes"].get<int>());
  EXPECT_TRUE(is_png(path("trajectories.png")));

  const CommandOutput table = teamtune("learn evaluate --policy " + path("p.json") + " --episodes 20");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("learned"), std::string::npos);
  EXPECT_NE(table.out.find("hand-coded"), std::string::npos);

  const CommandOutput baseline = teamtune("learn evaluate --episodes 20 --json");
  ASSERT_EQ(baseline.exit_code, 0) << baseline.err;
  EXPECT_FALSE(nlohmann::json::parse(baseline.out).contains("learned"));
}

// The kick task's four rows on the same starts: the JSON and the table say the same, and
// the episodes add up.
TEST_F(LearnCommandTest, EvaluateKickPrintsTheHandCodedSkillOnStillAndRollingBallsAtTwoNoiseLevels) {
  const CommandOutput result = teamtune("learn evaluate-kick --episodes 12 --seed 4 --json");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json["episodes"], 12);
  ASSERT_EQ(json["rows"].size(), 4U);
  std::vector<std::pair<std::string, double>> rows;
  for (const auto& row : json["rows"]) {
    rows.emplace_back(row["ball"].get<std::string>(), row["noise"].get<double>());
    const nlohmann::json& s = row["hand_coded"];
    EXPECT_EQ(s["episodes"], 12);
    EXPECT_EQ(s["kicked"].get<int>() + s["misdirected"].get<int>() + s["time_limit"].get<int>() + s["ball_out"].get<int>(),
              12);
    EXPECT_LE(s["on_target"].get<int>(), s["kicked"].get<int>());
  }
  const std::vector<std::pair<std::string, double>> expected{{"still", 1}, {"rolling", 1}, {"still", 10}, {"rolling", 10}};
  EXPECT_EQ(rows, expected);

  const CommandOutput table = teamtune("learn evaluate-kick --episodes 12 --seed 4");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  // the table's first row: ball, noise, approach, kicked, as the JSON says
  std::istringstream lines(table.out);
  std::string line;
  std::vector<std::string> first_row;
  while (std::getline(lines, line) && first_row.empty()) {
    std::istringstream words(line);
    std::vector<std::string> row{std::istream_iterator<std::string>(words), std::istream_iterator<std::string>()};
    if (!row.empty() && row[0] == "still") first_row = row;
  }
  ASSERT_GE(first_row.size(), 4U) << table.out;
  EXPECT_EQ(first_row[1], "x1");
  EXPECT_EQ(first_row[2], "hand-coded");
  EXPECT_EQ(first_row[3], std::to_string(json["rows"][0]["hand_coded"]["kicked"].get<int>())) << table.out;
  EXPECT_NE(table.err.find("rolling ball, noise x10"), std::string::npos) << table.err;
}

// learn kick writes the same policy from two processes with one seed; evaluate-kick plays
// it beside the hand-coded skill.
TEST_F(LearnCommandTest, LearnKickWritesAPolicyThatEvaluateKickPlays) {
  const CommandOutput first = teamtune("learn kick --episodes 40 --seed 6 -o " + path("k1.json"));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(first.out.find("policy written to " + path("k1.json")), std::string::npos) << first.out;
  const CommandOutput second = teamtune("learn kick --episodes 40 --seed 6 -o " + path("k2.json") + " --json");
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(read_file(path("k1.json")), read_file(path("k2.json")));
  EXPECT_EQ(nlohmann::json::parse(second.out)["episodes"], 40);
  const nlohmann::json policy = nlohmann::json::parse(read_file(path("k1.json")));
  EXPECT_EQ(policy["format"], "teamtune-kick-policy");
  EXPECT_EQ(policy["training"]["seed"], 6);

  const CommandOutput evaluated = teamtune("learn evaluate-kick --policy " + path("k1.json") + " --episodes 6 --json");
  ASSERT_EQ(evaluated.exit_code, 0) << evaluated.err;
  const nlohmann::json json = nlohmann::json::parse(evaluated.out);
  for (const auto& row : json["rows"]) {
    EXPECT_EQ(row["learned"]["episodes"], 6);
    EXPECT_EQ(row["hand_coded"]["episodes"], 6);
  }
  const CommandOutput table = teamtune("learn evaluate-kick --policy " + path("k1.json") + " --episodes 6");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("learned"), std::string::npos);
}

TEST_F(LearnCommandTest, BadInputIsOneLineOnStderrAndExitTwo) {
  auto expect_bad = [](const CommandOutput& output, const std::string& mentions) {
    EXPECT_EQ(output.exit_code, 2) << output.err;
    EXPECT_EQ(output.err_lines(), 1) << output.err;
    EXPECT_NE(output.err.find(mentions), std::string::npos) << output.err;
  };
  expect_bad(teamtune("learn evaluate --policy " + path("missing.json")), "missing.json");
  expect_bad(teamtune("learn approach --episodes 10 --noise -1 -o " + path("p.json")), "--noise");
  expect_bad(teamtune("learn approach --episodes 10"), "--output");
  expect_bad(teamtune("learn"), "subcommand");
  expect_bad(teamtune("learn evaluate-kick --episodes 0"), "--episodes");
  expect_bad(teamtune("learn evaluate-kick --seed -1"), "--seed");
  expect_bad(teamtune("learn kick --episodes 10"), "--output");
  expect_bad(teamtune("learn kick --episodes 10 --noise -1 -o " + path("k.json")), "--noise");
  expect_bad(teamtune("learn kick --episodes 10 -o " + path("nodir/k.json")), "nodir/k.json");
  expect_bad(teamtune("learn evaluate-kick --policy " + path("missing.json")), "missing.json");
  ASSERT_EQ(teamtune("learn approach --episodes 10 -o " + path("p.json")).exit_code, 0);
  nlohmann::json policy = nlohmann::json::parse(read_file(path("p.json")));
  policy["version"] = 99;
  std::ofstream(path("newer.json")) << policy.dump();
  expect_bad(teamtune("learn evaluate --policy " + path("newer.json")), "version = 99");
  // an approach policy is not a kick policy, nor a kick policy an approach policy
  expect_bad(teamtune("learn evaluate-kick --policy " + path("p.json")), "format = \"teamtune-approach-policy\"");
  ASSERT_EQ(teamtune("learn kick --episodes 5 -o " + path("k.json")).exit_code, 0);
  expect_bad(teamtune("learn evaluate --policy " + path("k.json")), "format = \"teamtune-kick-policy\"");
  nlohmann::json kick = nlohmann::json::parse(read_file(path("k.json")));
  kick["network"]["nodes"][0]["mean"][1] = nullptr;
  std::ofstream(path("nan.json")) << kick.dump();
  expect_bad(teamtune("learn evaluate-kick --policy " + path("nan.json")), "network.nodes[0].mean");
  std::ofstream(path("config.json")) << R"({"task": {"kick_margin": -1}})";
  expect_bad(teamtune("learn approach --episodes 10 --config " + path("config.json") + " -o " + path("q.json")),
             "kick_margin = -1");
  expect_bad(teamtune("learn approach --episodes 10 -o " + path("nodir/p.json")), "nodir/p.json");
}

TEST_F(LearnCommandTest, DatabaseKeepsTheRunItsTrainingAndItsEvaluations) {
  const std::string database = path("teamtune.db");
  const CommandOutput trained =
      teamtune("learn approach --episodes 120 --seed 2 --db " + database + " -o " + path("p.json"));
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(path("p.json")))["training"]["database_run"],
            "approach-seed2-episodes120-noise0.00");
  ASSERT_EQ(teamtune("learn evaluate --policy " + path("p.json") + " --episodes 30 --db " + database).exit_code, 0);
  ASSERT_EQ(teamtune("learn evaluate --policy " + path("p.json") + " --episodes 30 --noise 1 --db " + database)
                .exit_code,
            0);
  const db::Reader reader(database);
  const std::vector<db::LearningRunSummary> runs = reader.learning_runs();
  ASSERT_EQ(runs.size(), 1U);
  EXPECT_EQ(runs[0].name, "approach-seed2-episodes120-noise0.00");
  EXPECT_EQ(runs[0].algorithm, "reinforce-gng");
  EXPECT_EQ(runs[0].seed, 2U);
  EXPECT_EQ(runs[0].status, db::RunStatus::kFinished);
  EXPECT_EQ(runs[0].train_episodes, 120);
  EXPECT_EQ(runs[0].eval_episodes, 60);
  int noisy = 0;
  for (const db::LearningEpisode& episode : reader.learning_episodes(runs[0].id)) {
    if (episode.phase == db::EpisodePhase::kEval) {
      EXPECT_EQ(episode.trained_episodes, 120);
      noisy += episode.noise == 1.0 ? 1 : 0;
    } else {
      EXPECT_EQ(episode.trained_episodes, episode.number - 1);
    }
    EXPECT_EQ(episode.success, episode.time_to_kick.has_value());
  }
  EXPECT_EQ(noisy, 30);

  // the same run again is refused before training; the stored run is untouched
  const CommandOutput again =
      teamtune("learn approach --episodes 120 --seed 2 --db " + database + " -o " + path("p2.json"));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("already stored"), std::string::npos) << again.err;
  EXPECT_EQ(db::Reader(database).learning_runs()[0].train_episodes, 120);
}

// learn kick's database and curve: the run with every training episode, its outcome and
// time, the policy naming its run; a second run of that name is refused before training.
TEST_F(LearnCommandTest, LearnKickStoresItsTrainingAndDrawsTheCurve) {
  const std::string database = path("kick.db");
  const CommandOutput trained = teamtune("learn kick --episodes 30 --seed 3 --db " + database + " -o " + path("k.json") +
                                         " --curve " + path("curve.png") + " --curve-window 10");
  ASSERT_EQ(trained.exit_code, 0) << trained.err;
  EXPECT_NE(trained.out.find("learning curve drawn to " + path("curve.png")), std::string::npos) << trained.out;
  EXPECT_EQ(read_file(path("curve.png")).substr(1, 3), "PNG");
  EXPECT_EQ(nlohmann::json::parse(read_file(path("k.json")))["training"]["database_run"], "kick-seed3-episodes30-noise1.00");
  const db::Reader reader(database);
  const std::vector<db::LearningRunSummary> runs = reader.learning_runs();
  ASSERT_EQ(runs.size(), 1U);
  EXPECT_EQ(runs[0].algorithm, "reinforce-gng-kick");
  EXPECT_EQ(runs[0].status, db::RunStatus::kFinished);
  EXPECT_EQ(runs[0].train_episodes, 30);
  int kicked = 0;
  for (const db::LearningEpisode& episode : reader.learning_episodes(runs[0].id)) {
    const nlohmann::json stats = nlohmann::json::parse(episode.stats_json);
    EXPECT_EQ(episode.success, stats["outcome"] == "kicked") << episode.stats_json;
    EXPECT_EQ(episode.success, episode.time_to_kick.has_value());
    EXPECT_EQ(episode.noise, 1.0);
    kicked += episode.success ? 1 : 0;
  }
  EXPECT_GT(kicked, 0);

  const CommandOutput again = teamtune("learn kick --episodes 30 --seed 3 --db " + database + " -o " + path("k2.json"));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("already stored"), std::string::npos) << again.err;
  EXPECT_FALSE(std::filesystem::exists(path("k2.json")));
  const CommandOutput no_curve =
      teamtune("learn kick --episodes 30 -o " + path("k3.json") + " --curve " + path("nodir/c.png"));
  EXPECT_EQ(no_curve.exit_code, 2);
  EXPECT_NE(no_curve.err.find("nodir/c.png"), std::string::npos) << no_curve.err;
  EXPECT_FALSE(std::filesystem::exists(path("k3.json")));
}

}  // namespace
}  // namespace teamtune::app::testing
