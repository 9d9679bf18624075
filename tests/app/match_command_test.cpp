// teamtune match and the command line's contract: help, exit codes, one-line errors.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/app/cli.h"

namespace teamtune::app {
namespace {

using testing::teamtune;

TEST(CliTest, HelpListsTheSubcommands) {
  const auto top = teamtune("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("match"), std::string::npos);
  EXPECT_NE(top.out.find("bench"), std::string::npos);
  const auto match = teamtune("match --help");
  EXPECT_EQ(match.exit_code, 0);
  for (const char* option : {"--seed", "--left", "--right", "--half-seconds", "--config", "--noise", "--record", "--json"}) {
    EXPECT_NE(match.out.find(option), std::string::npos) << option;
  }
}

TEST(CliTest, BadUsageIsOneLineAndExitTwo) {
  for (const char* arguments : {"match --sed 3", "match --seed x", "nosuchcommand", "", "match --left rabbit",
                                "match --noise -1", "match --half-seconds 0", "match --config /nonexistent/m.json"}) {
    const auto run = teamtune(arguments);
    EXPECT_EQ(run.exit_code, 2) << arguments;
    EXPECT_EQ(run.err_lines(), 1) << arguments << ": " << run.err;
    EXPECT_TRUE(run.out.empty()) << arguments;
  }
  EXPECT_NE(teamtune("match --sed 3").err.find("--sed"), std::string::npos);
  EXPECT_NE(teamtune("match --left rabbit").err.find("rabbit"), std::string::npos);
  EXPECT_NE(teamtune("match --noise -1").err.find("vision.noise = -1"), std::string::npos);
}

// Seeds as typed: "-1", "", a sign or a value beyond 64 bits are refused, never wrapped.
TEST(CliTest, SeedsAreDecimalDigitsWithinSixtyFourBits) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"match --seed -1", "'-1' is not a seed"},
      {"match --seed ''", "'' is not a seed"},
      {"match --seed +5", "'+5' is not a seed"},
      {"match --seed 0x10", "'0x10' is not a seed"},
      {"match --seed 18446744073709551616", "18446744073709551616 does not fit in 64 bits"},
      {"match --seed 18446744073709551621", "18446744073709551621 does not fit in 64 bits"},
      {"tune --db /nonexistent/x.db --run r --seed -1", "'-1' is not a seed"},
      {"tune --db /nonexistent/x.db --run r --first-seed ''", "'' is not a seed"},
      {"learn approach -o /nonexistent/p.json --seed -3", "'-3' is not a seed"},
  };
  for (const auto& [arguments, message] : cases) {
    const auto run = teamtune(arguments);
    EXPECT_EQ(run.exit_code, 2) << arguments;
    EXPECT_EQ(run.err_lines(), 1) << arguments << ": " << run.err;
    EXPECT_NE(run.err.find(message), std::string::npos) << arguments << ": " << run.err;
  }
  // the largest seed is a seed, and played as itself
  const auto largest = teamtune("match --seed 18446744073709551615 --half-seconds 0.1 --json");
  ASSERT_EQ(largest.exit_code, 0) << largest.err;
  EXPECT_EQ(nlohmann::json::parse(largest.out)["seed"].get<std::uint64_t>(), 18446744073709551615ull);
}

TEST(CliTest, BadConfigFileNamesTheFileKeyAndValue) {
  const std::string path = ::testing::TempDir() + "/bad-match.json";
  std::ofstream(path) << R"({"ball": {"mass": 0.43, "colour": "red"}})";
  const auto unknown = teamtune("match --config " + path);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_EQ(unknown.err, "teamtune: " + path + ": ball.colour = \"red\": unknown key\n");
  std::ofstream(path, std::ios::trunc) << R"({"player": {"per_team": 0}})";
  EXPECT_NE(teamtune("match --config " + path).err.find("player.per_team = 0: must be in [1, 11]"), std::string::npos);
  std::ofstream(path, std::ios::trunc) << "{ not json";
  const auto malformed = teamtune("match --config " + path);
  EXPECT_EQ(malformed.exit_code, 2);
  EXPECT_NE(malformed.err.find(path + ": not valid JSON"), std::string::npos);
}

TEST(CliTest, BadWeightsFileIsExitTwoNamingTheKey) {
  const std::string defaults_file = std::string(TEAMTUNE_SOURCE_DIR) + "/evaluator/data/default_weights.json";
  std::ifstream in(defaults_file);
  ASSERT_TRUE(in) << defaults_file;
  const nlohmann::json defaults = nlohmann::json::parse(in);
  const std::string path = ::testing::TempDir() + "/bad-weights.json";
  auto expect_error = [&](const nlohmann::json& document, const std::string& key) {
    std::ofstream(path, std::ios::trunc) << document.dump(1);
    const auto run = teamtune("match --half-seconds 5 --left " + path);
    EXPECT_EQ(run.exit_code, 2) << key;
    EXPECT_EQ(run.err_lines(), 1) << run.err;
    EXPECT_NE(run.err.find(path + ": " + key), std::string::npos) << run.err;
  };
  nlohmann::json j = defaults;
  j["weights"]["ours_midfield"]["shot"] = 1.0;
  expect_error(j, "weights.ours_midfield.shot = 1.0: unknown goal function (expected one of: ball_near_opponent_goal");
  j = defaults;
  j["weights"]["midfield"] = j["weights"]["ours_midfield"];
  expect_error(j, "weights.midfield = {\"ball_far_from_own_goal\":0.3,");
  j = defaults;
  j["weights"]["theirs_defence"]["possession"] = -1;
  expect_error(j, "weights.theirs_defence.possession = -1: must be a finite number >= 0");
  j = defaults;
  j["weights"]["theirs_defence"].erase("possession");
  expect_error(j, "weights.theirs_defence.possession: missing");
  j = defaults;
  j["version"] = 9;
  expect_error(j, "version = 9: this teamtune reads weights version 1");
  // NaN cannot be written as JSON; a file that has it is refused by the key it stands at
  std::string text = defaults.dump(1);
  const std::size_t at = text.find("\"possession\": ", text.find("\"ours_attack\""));
  text.replace(text.find_first_of("0123456789", at), text.find_first_of(",\n", at) - text.find_first_of("0123456789", at), "NaN");
  std::ofstream(path, std::ios::trunc) << text;
  const auto nan = teamtune("match --half-seconds 5 --right " + path);
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.err.find("weights.ours_attack.possession: not valid JSON"), std::string::npos) << nan.err;
  // a valid weights file plays
  std::ofstream(path, std::ios::trunc) << defaults.dump(1);
  EXPECT_EQ(teamtune("match --half-seconds 5 --left " + path + " --right mrb").exit_code, 0);
}

TEST(CliTest, JsonResultHasTheDocumentedFields) {
  const auto run = teamtune("match --seed 5 --left chaser --right idle --half-seconds 20 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto result = nlohmann::json::parse(run.out);
  EXPECT_EQ(result["seed"], 5);
  EXPECT_TRUE(result["score"]["left"].is_number_integer());
  EXPECT_TRUE(result["score"]["right"].is_number_integer());
  EXPECT_EQ(result["hash"].get<std::string>().size(), 16U);
  EXPECT_TRUE(result["events"].is_array());
  EXPECT_TRUE(result["stats"]["left"].contains("kicks"));
  EXPECT_NEAR(result["simulated_seconds"].get<double>(), 40 + 2 * 2.0, 0.05);
  EXPECT_GT(result["wall_seconds"].get<double>(), 0);
}

// Determinism across processes: two runs of the binary agree bit for bit.
TEST(CliTest, SameSeedInTwoProcessesGivesTheSameMatch) {
  const auto a = teamtune("match --seed 12 --half-seconds 30 --json");
  const auto b = teamtune("match --seed 12 --half-seconds 30 --json");
  ASSERT_EQ(a.exit_code, 0);
  auto ja = nlohmann::json::parse(a.out);
  auto jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["hash"], jb["hash"]);
  ja.erase("wall_seconds");
  jb.erase("wall_seconds");
  EXPECT_EQ(ja, jb);
  const auto c = teamtune("match --seed 13 --half-seconds 30 --json");
  EXPECT_NE(nlohmann::json::parse(c.out)["hash"], ja["hash"]);
}

TEST(CliTest, RecordIsAVersionedDocumentEndingWithTheFinalScore) {
  const std::string path = ::testing::TempDir() + "/record.json";
  const auto run = teamtune("match --seed 3 --left chaser --right idle --half-seconds 60 --record " + path + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto result = nlohmann::json::parse(run.out);
  std::ifstream in(path);
  const auto record = nlohmann::json::parse(in);
  EXPECT_EQ(record["format"], "teamtune-match-record");
  EXPECT_EQ(record["version"], 1);
  const auto& frames = record["frames"];
  ASSERT_GT(frames.size(), 25U * 120);
  const auto& last = frames.back();
  EXPECT_EQ(last[4], result["score"]["left"]);
  EXPECT_EQ(last[5], result["score"]["right"]);
  EXPECT_EQ(record["modes"][last[2].get<int>()], "game_over");
  EXPECT_EQ(last.size(), 9U + 4 * 22);
  EXPECT_EQ(last[9 + 2 * 22], -1) << "no decision layer: no situation";
  // frames every 4 steps: 40 ms apart
  EXPECT_EQ(frames[2][0].get<int>() - frames[1][0].get<int>(), 40);
  EXPECT_EQ(record["result"]["hash"], result["hash"]);
}

TEST(CliTest, RecordToAnUnwritablePlaceFailsCleanly) {
  const auto run = teamtune("match --half-seconds 5 --record /nonexistent-dir/record.json");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("/nonexistent-dir/record.json"), std::string::npos);
}

}  // namespace
}  // namespace teamtune::app
