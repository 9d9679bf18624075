// Each goal function at points where docs/DECISION.md gives its value by hand, and within
// [0, 1] on the resulting situations of random scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "evaluator/evaluator.h"
#include "evaluator/goal_functions.h"
#include "tests/evaluator/scene.h"

namespace teamtune::evaluator {
namespace {

using namespace goal_parameters;

// A settled result with nobody known but what a test places.
ResultingSituation result_at(const Eigen::Vector2d& ball, Control control, int holder = 0) {
  ResultingSituation r;
  r.ball = ball;
  r.control = control;
  r.holder = holder;
  r.settled = true;
  return r;
}

void place_ours(ResultingSituation& r, int unum, const Eigen::Vector2d& p) {
  r.ours[unum - 1] = p;
  r.ours_known[unum - 1] = true;
}
void place_theirs(ResultingSituation& r, int unum, const Eigen::Vector2d& p) {
  r.theirs[unum - 1] = p;
  r.theirs_known[unum - 1] = true;
}

double value(GoalId goal, const ResultingSituation& r, const TeamAction& action = {}, std::int32_t previous = -1) {
  WorldSituation w;
  w.previous_action = previous;
  return goal_value(goal, r, w, action);
}

const pitch::FieldGeometry kField;

TEST(GoalFunctions, BallNearOpponentGoalAndFarFromOwnGoal) {
  EXPECT_DOUBLE_EQ(value(GoalId::kBallNearOpponentGoal, result_at(kField.opponent_goal(), Control::kOurs)), 1.0);
  EXPECT_DOUBLE_EQ(value(GoalId::kBallNearOpponentGoal, result_at(kField.own_goal(), Control::kOurs)), 0.0);
  EXPECT_DOUBLE_EQ(value(GoalId::kBallNearOpponentGoal, result_at({0, 0}, Control::kTheirs)), 0.5);
  EXPECT_DOUBLE_EQ(value(GoalId::kBallNearOpponentGoal, result_at({0, 0}, Control::kGoal)), 1.0);
  const double safe = kSafeFraction * kField.length;
  EXPECT_DOUBLE_EQ(value(GoalId::kBallFarFromOwnGoal, result_at(kField.own_goal(), Control::kOurs)), 0.0);
  EXPECT_DOUBLE_EQ(
      value(GoalId::kBallFarFromOwnGoal, result_at(kField.own_goal() + Eigen::Vector2d(0.5 * safe, 0), Control::kTheirs)),
      0.5);
  // the distance from the goal centre, in any direction
  EXPECT_DOUBLE_EQ(
      value(GoalId::kBallFarFromOwnGoal, result_at(kField.own_goal() + safe * Eigen::Vector2d(0.6, 0.8), Control::kOurs)),
      1.0);
  // saturated: out of the defensive third the ball is no safer further up
  EXPECT_DOUBLE_EQ(value(GoalId::kBallFarFromOwnGoal, result_at({0, 0}, Control::kOurs)), 1.0);
  EXPECT_DOUBLE_EQ(value(GoalId::kBallFarFromOwnGoal, result_at(kField.opponent_goal(), Control::kOurs)), 1.0);
}

TEST(GoalFunctions, Possession) {
  EXPECT_EQ(value(GoalId::kPossession, result_at({0, 0}, Control::kOurs)), 1.0);
  EXPECT_EQ(value(GoalId::kPossession, result_at({0, 0}, Control::kGoal)), 1.0);
  EXPECT_EQ(value(GoalId::kPossession, result_at({0, 0}, Control::kLoose)), 0.5);
  EXPECT_EQ(value(GoalId::kPossession, result_at({0, 0}, Control::kTheirs)), 0.0);
}

TEST(GoalFunctions, FreePassPartners) {
  ResultingSituation r = result_at({0, 0}, Control::kOurs, 2);
  place_ours(r, 2, {0, 0});
  place_ours(r, 3, {10, 5});
  place_ours(r, 4, {10, -5});
  place_ours(r, 5, {-10, 5});
  place_ours(r, 6, {-10, -5});
  place_theirs(r, 9, {40, 30});
  EXPECT_DOUBLE_EQ(value(GoalId::kFreePassPartners, r), 4 / kFreePartnersFull);
  place_theirs(r, 7, Eigen::Vector2d(10, 5) + Eigen::Vector2d(kFreeRadius - 0.1, 0));  // marks 3
  EXPECT_DOUBLE_EQ(value(GoalId::kFreePassPartners, r), 3 / kFreePartnersFull);
  place_theirs(r, 8, Eigen::Vector2d(-5, -2.5) + Eigen::Vector2d(0.3, -0.6).normalized() * (kLaneWidth - 0.2));  // in 6's lane
  EXPECT_DOUBLE_EQ(value(GoalId::kFreePassPartners, r), 2 / kFreePartnersFull);
  r.control = Control::kTheirs;
  EXPECT_EQ(value(GoalId::kFreePassPartners, r), 0.0);
}

TEST(GoalFunctions, ShotChance) {
  const Eigen::Vector2d ball(kField.half_length() - 10, 0);
  ResultingSituation r = result_at(ball, Control::kOurs);
  EXPECT_NEAR(value(GoalId::kShotChance, r), 1.0 - 10 / kShotRange, 1e-12);
  // an opponent 5 m in front covers 2 atan(kBlockRadius / 5) of the mouth 2 atan(3.66 / 10)
  place_theirs(r, 4, ball + Eigen::Vector2d(5, 0));
  const double mouth = 2 * std::atan2(kField.goal_width / 2, 10.0);
  const double blocked = 2 * std::atan2(kBlockRadius, 5.0);
  EXPECT_NEAR(value(GoalId::kShotChance, r), (mouth - blocked) / mouth * (1.0 - 10 / kShotRange), 1e-12);
  // one behind the ball covers nothing
  place_theirs(r, 4, ball - Eigen::Vector2d(5, 0));
  EXPECT_NEAR(value(GoalId::kShotChance, r), 1.0 - 10 / kShotRange, 1e-12);
  EXPECT_EQ(value(GoalId::kShotChance, result_at({kField.half_length() - kShotRange - 1, 0}, Control::kOurs)), 0.0);
  EXPECT_EQ(value(GoalId::kShotChance, result_at(ball, Control::kTheirs)), 0.0);
  EXPECT_EQ(value(GoalId::kShotChance, result_at(ball, Control::kGoal)), 1.0);
}

TEST(GoalFunctions, OpponentsCoveredCountsTheirFieldPlayers) {
  ResultingSituation r = result_at({0, 0}, Control::kTheirs);
  for (int k = 2; k <= 11; ++k) place_theirs(r, k, {3.0 * k, 20});
  place_theirs(r, 1, kField.opponent_goal());
  for (int k = 2; k <= 5; ++k) place_ours(r, k, Eigen::Vector2d(3.0 * k, 20 - kCoverRadius + 0.5));
  place_ours(r, 6, kField.opponent_goal());  // beside their goalie, who does not count
  EXPECT_DOUBLE_EQ(value(GoalId::kOpponentsCovered, r), 0.4);
}

TEST(GoalFunctions, PlayersInAttackingAreaAndDefensiveShape) {
  ResultingSituation r = result_at({0, 0}, Control::kOurs);
  for (int j = 2; j <= 11; ++j) place_ours(r, j, {j <= 4 ? -5.0 : kField.length / 6 + 1, 0});
  place_ours(r, 1, kField.own_goal());  // the goalie counts in neither
  EXPECT_DOUBLE_EQ(value(GoalId::kPlayersInAttackingArea, r), 1.0);  // 7 beyond L/6, saturated
  EXPECT_DOUBLE_EQ(value(GoalId::kDefensiveShape, r), 3 / kCoverFull);
  for (int j = 5; j <= 6; ++j) place_ours(r, j, {-1.0, 3});
  EXPECT_DOUBLE_EQ(value(GoalId::kDefensiveShape, r), 1.0);  // five behind: saturates at kCoverFull
  for (int j = 2; j <= 11; ++j) place_ours(r, j, {j <= 8 ? -5.0 : kField.length / 6 + 1, 0});
  EXPECT_DOUBLE_EQ(value(GoalId::kPlayersInAttackingArea, r), 3 / kAttackersFull);
  for (int j = 2; j <= 11; ++j) place_ours(r, j, {kField.length / 6 + 1, 0});
  EXPECT_DOUBLE_EQ(value(GoalId::kPlayersInAttackingArea, r), 1.0);  // saturates at kAttackersFull
  EXPECT_DOUBLE_EQ(value(GoalId::kDefensiveShape, r), 0.0);
}

TEST(GoalFunctions, SpaceAroundBallHolder) {
  ResultingSituation r = result_at({0, 0}, Control::kOurs, 5);
  place_theirs(r, 3, {3, 4});
  EXPECT_DOUBLE_EQ(value(GoalId::kSpaceAroundBallHolder, r), 5 / kSpaceFull);
  place_theirs(r, 3, {30, 4});
  EXPECT_DOUBLE_EQ(value(GoalId::kSpaceAroundBallHolder, r), 1.0);
  r.control = Control::kLoose;
  EXPECT_EQ(value(GoalId::kSpaceAroundBallHolder, r), 0.0);
}

TEST(GoalFunctions, MaintainIsOneForThePreviousTeamActionOnly) {
  const TeamAction pass{TeamActionKind::kPass, 5, 7, kToFeet};
  const TeamAction same_plan_other_form{TeamActionKind::kPass, 5, 7, kIntoSpace};
  const TeamAction other{TeamActionKind::kPass, 5, 8, kToFeet};
  const ResultingSituation r = result_at({0, 0}, Control::kOurs);
  EXPECT_EQ(value(GoalId::kMaintain, r, pass, pass.code()), 1.0);
  EXPECT_EQ(value(GoalId::kMaintain, r, same_plan_other_form, pass.code()), 1.0);
  EXPECT_EQ(value(GoalId::kMaintain, r, other, pass.code()), 0.0);
  EXPECT_EQ(value(GoalId::kMaintain, r, pass, -1), 0.0);
}

TEST(GoalFunctions, EveryGoalStaysWithinZeroAndOneOnRandomScenes) {
  std::mt19937_64 random(20261214);
  for (int n = 0; n < 300; ++n) {
    WorldSituation w = test::random_scene(random);
    const BallAnalysis ball = analyse_ball(w);
    const TacticalSituation situation = classify(w, ball);
    for (const TeamAction& action : candidate_actions(situation, w, ball)) {
      Prediction p = predict(action, situation, w, ball);
      ASSERT_GE(p.success, 0.0);
      ASSERT_LE(p.success, 1.0);
      settle(p.result, w);
      settle(p.failure, w);
      for (int g = 0; g < kGoalCount; ++g) {
        for (const ResultingSituation* r : {&p.result, &p.failure}) {
          const double v = goal_value(static_cast<GoalId>(g), *r, w, action);
          ASSERT_TRUE(v >= 0.0 && v <= 1.0) << goal_name(static_cast<GoalId>(g)) << " = " << v;
        }
      }
    }
  }
}

TEST(GoalFunctions, NamesRoundTrip) {
  for (int g = 0; g < kGoalCount; ++g) {
    EXPECT_EQ(goal_from_name(goal_name(static_cast<GoalId>(g))), static_cast<GoalId>(g));
  }
  EXPECT_FALSE(goal_from_name("possesion"));
}

}  // namespace
}  // namespace teamtune::evaluator
