// MatchConfig: defaults, JSON overrides and their errors.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "simcore/match_config.h"

namespace teamtune::simcore {
namespace {

using nlohmann::json;

std::string error_of(const json& overrides) {
  try {
    MatchConfig::from_json(overrides, "match.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MatchConfigTest, DefaultsAreTheServerFigures) {
  const MatchConfig c;
  EXPECT_EQ(c.field.length, 105);
  EXPECT_EQ(c.ball.radius, 0.111);
  EXPECT_EQ(c.player.radius, 0.22);
  EXPECT_EQ(c.kick.margin, 0.07);
  EXPECT_EQ(c.drive.force_factor, 4.2);
  EXPECT_EQ(c.vision.interval, 0.2);
  EXPECT_EQ(c.referee.half_seconds, 300);
  EXPECT_EQ(c.physics.step, 0.01);
}

TEST(MatchConfigTest, OverridesApplyAndRoundTrip) {
  const MatchConfig c = MatchConfig::from_json({{"ball", {{"mass", 0.42}}}, {"referee", {{"half_seconds", 60}}}}, "x");
  EXPECT_EQ(c.ball.mass, 0.42);
  EXPECT_EQ(c.referee.half_seconds, 60);
  EXPECT_EQ(c.field.length, 105);
  const MatchConfig again = MatchConfig::from_json(c.to_json(), "x");
  EXPECT_EQ(again.to_json(), c.to_json());
}

TEST(MatchConfigTest, ErrorsNameTheSourceTheKeyAndTheValue) {
  EXPECT_EQ(error_of({{"ball", {{"radus", 0.1}}}}), "match.json: ball.radus = 0.1: unknown key");
  EXPECT_EQ(error_of({{"bal", {{"radius", 0.1}}}}), "match.json: bal = {\"radius\":0.1}: unknown key");
  EXPECT_EQ(error_of({{"ball", {{"radius", -1}}}}), "match.json: ball.radius = -1: must be in [0.01, 1]");
  EXPECT_EQ(error_of({{"ball", {{"radius", "big"}}}}), "match.json: ball.radius = \"big\": must be a number");
  EXPECT_EQ(error_of({{"player", {{"per_team", 12}}}}), "match.json: player.per_team = 12: must be in [1, 11]");
  EXPECT_EQ(error_of({{"player", {{"per_team", 2.5}}}}), "match.json: player.per_team = 2.5: must be an integer");
  EXPECT_EQ(error_of({{"field", {{"random_size", 1}}}}), "match.json: field.random_size = 1: must be true or false");
  EXPECT_EQ(error_of({{"ball", 3}}), "match.json: ball = 3: must be a JSON object");
  EXPECT_EQ(error_of({{"vision", {{"interval", 0.205}}}}),
            "match.json: vision.interval = 0.205: must be a whole number of physics.step");
  EXPECT_EQ(error_of(json::array()), "match.json: (document) = []: must be a JSON object");
}

TEST(MatchConfigTest, MalformedFileNamesTheFile) {
  const std::string path = ::testing::TempDir() + "/malformed.json";
  std::ofstream(path) << "{\"ball\": {\"mass\": 0.4,,}";
  try {
    MatchConfig::from_file(path);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    // the file, the object the syntax error is in, the byte
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ball: not valid JSON (byte 23)", 0), 0U) << e.what();
  }
  EXPECT_THROW(MatchConfig::from_file(::testing::TempDir() + "/absent.json"), std::invalid_argument);
}

}  // namespace
}  // namespace teamtune::simcore
