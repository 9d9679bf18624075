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

// Drag the integration cannot follow (docs/FILE-FORMATS.md, "Limits of the physics"):
// the cases that made ODE abort, refused with the limit; the limit itself accepted.
TEST(MatchConfigTest, DragBeyondWhatTheIntegrationFollowsIsRefusedWithItsLimit) {
  EXPECT_EQ(error_of({{"ball", {{"angular_drag", 5}}}}),
            "match.json: ball.angular_drag = 5: must be at most 0.2119 with ball.mass 0.43 kg, ball.radius 0.111 m "
            "and physics.step 0.01 s (0.4 mass radius^2 / step): stronger drag reverses the spin within one step "
            "and the integration diverges");
  EXPECT_NE(error_of({{"player", {{"mass", 1}}}}).find("player.angular_drag = 12: must be at most 1.936 with player.mass 1 kg"),
            std::string::npos);
  EXPECT_NE(error_of({{"player", {{"angular_drag", 500}}}}).find("must be at most 145.2"), std::string::npos);
  EXPECT_NE(error_of({{"ball", {{"drag", 100}}}}).find("ball.drag = 100: must be at most 43 with ball.mass 0.43 kg"),
            std::string::npos);
  EXPECT_NE(error_of({{"ball", {{"random_mass", true}, {"drag", 41.5}}}}).find("must be at most 41 with the lightest"),
            std::string::npos);
  EXPECT_NE(error_of({{"physics", {{"step", 0.1}}}, {"player", {{"angular_drag", 15}}}})
                .find("player.angular_drag = 15: must be at most 14.52"),
            std::string::npos);
  EXPECT_EQ(error_of({{"player", {{"angular_drag", 145.2}}}, {"ball", {{"drag", 43}, {"angular_drag", 0.2119}}}}), "");
}

}  // namespace
}  // namespace teamtune::simcore
