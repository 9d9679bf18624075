// The learned kick's view and action (agent/kick_approach.h) on exact percepts, and the
// kick policy file (agent/kick_policy.h): what a trained approach reads and plays.
#include "agent/kick_approach.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "agent/kick_policy.h"
#include "agent/skills.h"
#include "agent/team.h"
#include "tests/agent/exact_percept.h"

namespace teamtune::agent {
namespace {

WorldModel seeing(const Eigen::Vector2d& self, const Eigen::Vector2d& ball) {
  WorldModel world;
  world.update(exact_percept(1.0, self, {ball.x(), ball.y(), 0.111}));
  return world;
}

TEST(KickApproachTest, FeaturesPlaceThePlayerRoundTheBallInTheFrameOfTheKickLine) {
  const Eigen::Vector2d ball(1, 0);
  const Eigen::Vector2d target(11, 0);  // the kick line runs along +x
  const WorldModel behind = seeing({0, 0}, ball);
  const KickFeatures f = kick_features(behind, target);
  const double gap = 1.0 - behind.game().field.player_radius - behind.game().field.ball_radius;
  EXPECT_NEAR(f[0], gap / (gap + 1), 1e-6);
  EXPECT_NEAR(f[1], 0, 1e-6) << "straight behind the ball";
  for (int i = 2; i < kKickFeatureCount; ++i) EXPECT_NEAR(f[i], 0, 1e-6) << "at rest: feature " << i;
  EXPECT_NEAR(std::abs(kick_features(seeing({2, 0}, ball), target)[1]), 1, 1e-6) << "in front of the ball";
  EXPECT_NEAR(kick_features(seeing({1, -1}, ball), target)[1], 0.5, 1e-6) << "beside it, counter-clockwise";
  EXPECT_NEAR(kick_features(seeing({1, 1}, ball), target)[1], -0.5, 1e-6) << "beside it, clockwise";
  // the shaping potential: nearer the kick spot is worth more
  EXPECT_GT(kick_shaping_potential(f, behind), kick_shaping_potential(kick_features(seeing({2, 0}, ball), target), behind));
}

TEST(KickApproachTest, AnActionTurnsASwingWaypointRoundTheBallAndScalesTheStopHorizon) {
  const Eigen::Vector2d ball(1, 0);
  const ApproachPlan swing{{0.65, 0}, 0.8, 0.2};  // passed at 0.8 m/s, 0.35 m behind the ball on a kick line along +x
  const ApproachPlan same = refined_approach(swing, ball, {0, 0});
  EXPECT_NEAR((same.waypoint - swing.waypoint).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(same.speed, 0.8) << "the plan's arrival speed";
  EXPECT_DOUBLE_EQ(same.horizon, 0.2) << "action 0: one vision interval";
  const ApproachPlan turned = refined_approach(swing, ball, {1, -1});
  const double r = 0.35 / std::sqrt(2.0);
  EXPECT_NEAR(turned.waypoint.x(), 1 - r, 1e-12);
  EXPECT_NEAR(turned.waypoint.y(), -r, 1e-12) << "45 degrees counter-clockwise round the ball";
  EXPECT_DOUBLE_EQ(turned.horizon, 0.2 / std::sqrt(2.0)) << "a harder stop";
  EXPECT_DOUBLE_EQ(refined_approach(swing, ball, {0, 1}).horizon, 0.2 * std::sqrt(2.0)) << "a softer one";
  EXPECT_NEAR(refined_approach(swing, ball, {-2, 0}).waypoint.y(), r, 1e-12) << "clipped to -1";
  EXPECT_DOUBLE_EQ(refined_approach(swing, ball, {0, 5}).horizon, 0.2 * std::sqrt(2.0)) << "clipped to 1";
  // the kick spot, where the plan stops, stays on the kick line
  const ApproachPlan spot{{0.65, 0}, 0, 0.2};
  EXPECT_NEAR((refined_approach(spot, ball, {1, 0}).waypoint - spot.waypoint).norm(), 0, 1e-12);
}

// stop_from's two commands bring the rolling model to the point, moving with it.
TEST(KickApproachTest, StopFromReachesAMovingPointInTwoCommands) {
  const WorldModel world = seeing({0, 0}, {1, 0});
  const Skills skills(world);
  const evaluator::model::Rolling& rolling = world.rolling();
  Eigen::Vector2d offset(-0.02, 0.01);  // m from the point
  Eigen::Vector2d velocity(0.25, -0.05);  // m/s, ours
  const Eigen::Vector2d point_velocity(0.3, -0.1);
  for (int command = 0; command < 2; ++command) {
    const Commands c = skills.stop_from(offset, velocity, Skills::kStopHorizon, point_velocity);
    const Eigen::Vector2d force = c.drive.head<2>() * evaluator::model::kForcePerDrive;
    ASSERT_LT(force.norm(), evaluator::model::kMaxDriveForce) << "within the limit: the plan is exact";
    offset += rolling.displacement(velocity, force, Skills::kStopHorizon) - point_velocity * Skills::kStopHorizon;
    velocity = rolling.velocity_after(velocity, force, Skills::kStopHorizon);
  }
  EXPECT_NEAR(offset.norm(), 0, 1e-9);
  EXPECT_NEAR((velocity - point_velocity).norm(), 0, 1e-9);
}

// A two-node network: node 0 at the origin, node 1 20 RBF widths away, so at the origin
// the mean action is node 0's means.
KickPolicy two_node_policy() {
  gng::GrowingNeuralGasConfig gng;
  gng.dimension = kKickFeatureCount;
  gng.outputs = kKickPolicyOutputs;
  gng.width_factor = 0.05;  // x the edge's 10 m
  std::vector<double> positions(2 * kKickFeatureCount, 0.0);
  positions[kKickFeatureCount] = 10;
  const std::vector<double> outputs{0.25, -0.5, -1, -1, 3, /* node 1 */ -0.75, 0.5, -1, -1, 2};
  return KickPolicy{gng::GrowingNeuralGas(gng, positions, {0, 0}, outputs, {{0, 1, 0}}, 7),
                    nlohmann::json{{"seed", 3}}};
}

TEST(KickPolicyTest, PlaysTheActorsMeanAndItsFileRoundTrips) {
  const KickPolicy policy = two_node_policy();
  const KickAction at_origin = policy.mean_action(KickFeatures{});
  EXPECT_NEAR(at_origin[0], 0.25, 1e-9);
  EXPECT_NEAR(at_origin[1], -0.5, 1e-9);
  const nlohmann::json file = kick_policy_to_json(policy);
  EXPECT_EQ(file["format"], kKickPolicyFormat);
  EXPECT_EQ(file["training"]["seed"], 3);
  const KickPolicy again = kick_policy_from_json(file, "p.json");
  EXPECT_EQ(kick_policy_to_json(again), file);
  PolicyKickApproach approach(std::make_shared<const KickPolicy>(again));
  const WorldModel world = seeing({0, 0}, {1, 0});
  EXPECT_EQ(approach.act(KickFeatures{}, world), at_origin);
  EXPECT_EQ(approach.clone()->act(KickFeatures{}, world), at_origin);
}

TEST(KickPolicyTest, BadFilesNameTheKeyAndValue) {
  const nlohmann::json good = kick_policy_to_json(two_node_policy());
  const auto message = [](const nlohmann::json& document) -> std::string {
    try {
      kick_policy_from_json(document, "p.json");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(accepted)";
  };
  nlohmann::json wrong_task = good;
  wrong_task["format"] = "teamtune-approach-policy";
  EXPECT_NE(message(wrong_task).find("format = \"teamtune-approach-policy\""), std::string::npos) << message(wrong_task);
  nlohmann::json newer = good;
  newer["version"] = 99;
  EXPECT_NE(message(newer).find("version = 99"), std::string::npos) << message(newer);
  nlohmann::json not_a_number = good;
  not_a_number["network"]["nodes"][1]["mean"][0] = nullptr;  // what a NaN becomes in JSON
  EXPECT_NE(message(not_a_number).find("network.nodes[1].mean"), std::string::npos) << message(not_a_number);
  nlohmann::json infinite = good;
  infinite["network"]["nodes"][0]["value"] = 1e308 * 10;
  EXPECT_NE(message(infinite).find("p.json"), std::string::npos) << message(infinite);
  nlohmann::json short_position = good;
  short_position["network"]["nodes"][0]["position"] = {0, 0};
  EXPECT_NE(message(short_position).find("network.nodes[0].position"), std::string::npos) << message(short_position);
  nlohmann::json bad_edge = good;
  bad_edge["network"]["edges"] = {{0, 5, 0}};
  EXPECT_NE(message(bad_edge).find("p.json: network:"), std::string::npos) << message(bad_edge);
}

// `mrb-learned` is the default team whose kick_to approaches by the compiled-in policy,
// which is a trained one (agent/data/kick_policy.json, written by `teamtune learn kick`).
TEST(KickPolicyTest, TheTeamMrbLearnedPlaysTheCompiledInPolicy) {
  const TeamSpec learned = parse_team_spec("mrb-learned");
  EXPECT_TRUE(learned.decision_layer);
  EXPECT_EQ(learned.weights.values(), evaluator::Weights::defaults().values());
  ASSERT_NE(learned.kick_policy, nullptr);
  EXPECT_EQ(learned.kick_policy, builtin_kick_policy()) << "read once, shared";
  EXPECT_EQ(learned.kick_policy->network.size(), learned.kick_policy->network.config().max_nodes);
  EXPECT_GT(learned.kick_policy->training.at("episodes").get<int>(), 0);
  EXPECT_EQ(parse_team_spec("mrb").kick_policy, nullptr);
  EXPECT_EQ(parse_team_spec("simple").kick_policy, nullptr);
}

}  // namespace
}  // namespace teamtune::agent
