// The world model on hand-made percepts: exact geometry, so every expectation is known.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "agent/field.h"
#include "agent/world_model.h"
#include "tests/agent/exact_percept.h"

namespace teamtune::agent {
namespace {

TEST(WorldModelTest, ExactFlagsGiveTheExactPosition) {
  WorldModel world;
  world.update(exact_percept(1.0, {-12.5, 7.25}, {0, 0, 0.111}));
  ASSERT_TRUE(world.has_seen());
  EXPECT_NEAR(world.self_position().x(), -12.5, 1e-6);
  EXPECT_NEAR(world.self_position().y(), 7.25, 1e-6);
  EXPECT_NEAR(world.vision_time(), 1.0, 1e-12);
  EXPECT_NEAR(world.action_time(), 1.2, 1e-12) << "decisions are for when the command takes effect";
  EXPECT_TRUE(world.opponent(7).known);
  EXPECT_NEAR(world.opponent(7).position.x(), 10.0, 1e-6);
}

TEST(WorldModelTest, NoisyFlagsAreWeightedByTheirAccuracyAndFiltered) {
  // a far flag with a large error moves the estimate little; the filter averages
  WorldModel world;
  const Eigen::Vector2d truth(20, -10);
  for (int k = 0; k < 30; ++k) {
    Percept p = exact_percept(0.2 * k, truth, {0, 0, 0.111});
    // bias the farthest corner's distance by 0.5 m, alternating in sign
    p.vision.flags[static_cast<int>(Flag::kOwnCornerLeft)].distance += (k % 2 == 0 ? 0.5 : -0.5);
    world.update(p);
  }
  EXPECT_LT((world.self_position() - truth).norm(), 0.05);
  EXPECT_GT(world.noise_level(), 1.0) << "flags that disagree raise the estimated noise level";
}

TEST(WorldModelTest, OwnDriveIsUsedToPredictOwnMotion) {
  WorldModel world;
  world.update(exact_percept(1.0, {0, 0}, {5, 5, 0.111}));
  Commands drive;
  drive.set_drive({100, 0, 0});
  world.note_sent(drive);  // takes effect at 1.2 s
  const Eigen::Vector2d at_effect = world.self_position_at(1.2);
  EXPECT_NEAR(at_effect.x(), 0.0, 1e-9);
  // two seconds of full drive from rest: x = vt (t - tau (1 - e^{-t/tau}))
  const evaluator::model::Rolling rolling = world.rolling();
  const double t = 2.0;
  const double expected = rolling.terminal_speed() * (t - rolling.tau * (1 - std::exp(-t / rolling.tau)));
  EXPECT_NEAR(world.self_position_at(1.2 + t).x(), expected, 1e-9);
  EXPECT_NEAR(world.self_velocity_at(1.2 + 10).x(), rolling.terminal_speed(), 1e-3);
}

TEST(WorldModelTest, BallVelocityComesFromFittingTheRollingDragModel) {
  // a ball rolling at 4 m/s along x from (0, 2) at t = 0: x(t) = v tau (1 - e^{-t/tau})
  WorldModel world;
  const double tau = evaluator::model::kBallRollingTau;
  auto ball_at = [tau](double t) { return Eigen::Vector3d(4.0 * tau * (1 - std::exp(-t / tau)), 2.0, 0.111); };
  for (int k = 0; k <= 5; ++k) world.update(exact_percept(0.2 * k, {-3, 0}, ball_at(0.2 * k)));
  EXPECT_NEAR(world.ball_velocity_at(1.0).x(), 4.0 * std::exp(-1.0 / tau), 0.01);
  EXPECT_NEAR(world.ball_velocity_at(1.0).y(), 0.0, 0.01);
  EXPECT_NEAR(world.ball_position_at(2.0).x(), ball_at(2.0).x(), 0.02);
  EXPECT_FALSE(world.ball_in_flight());
}

TEST(WorldModelTest, AKickStartsANewSegment) {
  WorldModel world;
  // at rest at (1, 0) ...
  for (int k = 0; k < 5; ++k) world.update(exact_percept(0.2 * k, {-3, 0}, {1, 0, 0.111}));
  EXPECT_LT(world.ball_velocity_at(0.8).norm(), 0.01);
  // ... then kicked along y at 0.85 s: 6 m/s
  const double tau = evaluator::model::kBallRollingTau;
  auto kicked = [tau](double t) { return Eigen::Vector3d(1, 6.0 * tau * (1 - std::exp(-(t - 0.85) / tau)), 0.111); };
  world.update(exact_percept(1.0, {-3, 0}, kicked(1.0)));
  world.update(exact_percept(1.2, {-3, 0}, kicked(1.2)));
  world.update(exact_percept(1.4, {-3, 0}, kicked(1.4)));
  EXPECT_GE(world.ball_segment_start(), 0.8);
  EXPECT_NEAR(world.ball_velocity_at(1.4).y(), 6.0 * std::exp(-(1.4 - 0.85) / tau), 0.1);
}

TEST(WorldModelTest, ABeamOrTheRefereeMovingUsResetsTheFilter) {
  WorldModel world;
  for (int k = 0; k < 5; ++k) world.update(exact_percept(0.2 * k, {-10, 0}, {0, 0, 0.111}));
  world.update(exact_percept(1.0, {-25, 8}, {0, 0, 0.111}));
  EXPECT_LT((world.self_position() - Eigen::Vector2d(-25, 8)).norm(), 1e-6);
}

}  // namespace
}  // namespace teamtune::agent
