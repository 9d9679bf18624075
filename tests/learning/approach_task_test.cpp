// The approach task: differential-drive kinematics and the rolling ball against closed
// forms, the kick condition of Fig. 2a of the Mainz Rolling Brains team description
// (RoboCup 2005), episode ends, noise streams, the config file.
#include "learning/approach_task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "learning/approach_learning.h"
#include "learning/hand_coded_controller.h"

namespace teamtune::learning {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

class ApproachTaskTest : public ::testing::Test {
 protected:
  // the ball far away and still, so nothing ends the episode early
  ApproachState quiet_start() const {
    ApproachState start;
    start.ball_position = {0, 5};
    start.target = {0, 20};
    return start;
  }
  ApproachTaskConfig task;
};

TEST_F(ApproachTaskTest, WheelSpeedsKeepTheOuterWheelAtFullSpeed) {
  const double v = task.max_wheel_speed;
  EXPECT_DOUBLE_EQ(wheel_speeds(0, v).left, v);
  EXPECT_DOUBLE_EQ(wheel_speeds(0, v).right, v);
  EXPECT_DOUBLE_EQ(wheel_speeds(0.5, v).left, 0);  // pivot on the left wheel
  EXPECT_DOUBLE_EQ(wheel_speeds(0.5, v).right, v);
  EXPECT_DOUBLE_EQ(wheel_speeds(-1, v).left, v);  // on the spot, clockwise
  EXPECT_DOUBLE_EQ(wheel_speeds(-1, v).right, -v);
  EXPECT_DOUBLE_EQ(wheel_speeds(7, v).right, -wheel_speeds(-7, v).right);  // clipped to +-1
  EXPECT_DOUBLE_EQ(wheel_speeds(7, v).left, -v);
}

TEST_F(ApproachTaskTest, StraightDrivingAndTurningOnTheSpotMatchTheKinematics) {
  ApproachEpisode straight(task, quiet_start(), 1);
  for (int i = 0; i < 10; ++i) straight.step(0);  // 1 s
  EXPECT_NEAR(straight.state().robot_position.x(), task.max_wheel_speed, 1e-12);
  EXPECT_NEAR(straight.state().robot_position.y(), 0, 1e-12);

  ApproachEpisode spin(task, quiet_start(), 1);
  spin.step(1);  // 0.1 s at omega = 2 v / b, not moving
  EXPECT_NEAR(spin.state().robot_heading, 0.1 * 2 * task.max_wheel_speed / task.wheel_base, 1e-12);
  EXPECT_NEAR(spin.state().robot_position.norm(), 0, 1e-12);
}

TEST_F(ApproachTaskTest, ConstantTurningDrivesACircleOfTheKinematicRadius) {
  // action 0.25: v = 0.75 v_max, omega = 0.5 v_max / b, radius v / omega = 1.5 b
  ApproachEpisode arc(task, quiet_start(), 1);
  const double v = 0.75 * task.max_wheel_speed;
  const double omega = 0.5 * task.max_wheel_speed / task.wheel_base;
  for (int i = 0; i < 10; ++i) arc.step(0.25);
  const double t = 1.0;
  const double radius = v / omega;
  EXPECT_NEAR(radius, 1.5 * task.wheel_base, 1e-12);
  EXPECT_NEAR(arc.state().robot_position.x(), radius * std::sin(omega * t), 1e-9);
  EXPECT_NEAR(arc.state().robot_position.y(), radius * (1 - std::cos(omega * t)), 1e-9);
  EXPECT_NEAR(arc.state().robot_heading, omega * t, 1e-9);
}

TEST_F(ApproachTaskTest, TheBallRollsWithTheLeaguesDragTimeConstant) {
  ApproachState start = quiet_start();
  start.ball_position = {-3, 0};
  start.ball_velocity = {0, 1.0};
  start.target = {-3, 20};
  ApproachEpisode episode(task, start, 1);
  episode.step(1);  // spin on the spot for tau = 2 s
  for (int i = 1; i < 20; ++i) episode.step(1);
  const double tau = task.ball_time_constant;
  EXPECT_NEAR(episode.state().ball_velocity.y(), std::exp(-1.0), 1e-12);
  EXPECT_NEAR(episode.state().ball_position.y(), tau * (1 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(tau, 1.4 * 0.43 / 0.3, 0.01);  // rolling solid sphere: (1 + 2/5) m / c
}

TEST_F(ApproachTaskTest, KickConditionIsDistanceHeadingAndKickDirection) {
  const double touching = task.robot_radius + task.ball_radius;
  auto kickable_at = [this](double centre_distance, double bearing_deg, double target_deg) {
    Observation seen;
    seen.ball = centre_distance * Eigen::Vector2d(std::cos(bearing_deg * kDegree), std::sin(bearing_deg * kDegree));
    const double kick = (bearing_deg + target_deg) * kDegree;  // direction ball -> target
    seen.target = seen.ball + 10 * Eigen::Vector2d(std::cos(kick), std::sin(kick));
    return kickable(kick_geometry(seen, task), task);
  };
  EXPECT_TRUE(kickable_at(touching + 0.05, 0, 0));
  EXPECT_TRUE(kickable_at(touching + 0.069, 22, -14));
  EXPECT_FALSE(kickable_at(touching + 0.071, 0, 0));   // d^B >= 0.07 m
  EXPECT_FALSE(kickable_at(touching - 0.01, 0, 0));    // the ball inside the robot (no collisions)
  EXPECT_FALSE(kickable_at(touching + 0.05, 23, 0));   // alpha^B >= 22.5 deg
  EXPECT_FALSE(kickable_at(touching + 0.05, -23, 0));
  EXPECT_FALSE(kickable_at(touching + 0.05, 0, 16));   // a^T >= 15 deg
  EXPECT_FALSE(kickable_at(touching + 0.05, 0, -16));

  Observation seen;
  seen.ball = {0.3, 0.3};
  seen.target = {0.3, 10.3};
  const KickGeometry geometry = kick_geometry(seen, task);
  EXPECT_NEAR(geometry.gap, std::sqrt(0.18) - touching, 1e-12);
  EXPECT_NEAR(geometry.ball_angle, 45 * kDegree, 1e-12);
  EXPECT_NEAR(geometry.target_angle, 45 * kDegree, 1e-12);  // kick towards +45 deg, target at +90 deg
}

TEST_F(ApproachTaskTest, EpisodeEndsOnTheKickWithMinusTheElapsedTimeAsReward) {
  ApproachState start;
  start.ball_position = {0.6, 0};
  start.target = {10, 0};
  ApproachEpisode episode(task, start, 1);
  // the gap 0.6 - 0.331 = 0.269 m shrinks below 0.07 m after ceil(0.199 / 0.016) = 13
  // physics steps: one whole decision of 10 steps, then 3 steps of the second
  const StepResult first = episode.step(0);
  EXPECT_EQ(first.outcome, Outcome::kRunning);
  EXPECT_NEAR(first.reward, -0.1, 1e-12);
  const StepResult step = episode.step(0);
  EXPECT_EQ(step.outcome, Outcome::kKicked);
  EXPECT_EQ(episode.state().step, 13);
  EXPECT_NEAR(step.reward, -0.03, 1e-12);
  EXPECT_NEAR(step.seconds, 0.03, 1e-12);
  EXPECT_NEAR(episode.kick_direction(), 0, 1e-12);
  EXPECT_EQ(episode.step(0).outcome, Outcome::kKicked);  // finished episodes stay finished
}

TEST_F(ApproachTaskTest, EpisodeEndsOnTheTimeLimitAndWhenTheBallLeavesTheRegion) {
  ApproachEpisode waiting(task, quiet_start(), 1);
  StepResult step;
  int decisions = 0;
  while (!waiting.finished()) {
    step = waiting.step(1);
    ++decisions;
  }
  EXPECT_EQ(waiting.outcome(), Outcome::kTimeLimit);
  EXPECT_EQ(decisions, 100);
  EXPECT_NEAR(waiting.seconds(), task.time_limit, 1e-12);
  EXPECT_NEAR(step.reward, -0.1 - task.failure_penalty, 1e-12);

  ApproachState start = quiet_start();
  start.ball_position = {5.9, 0};
  start.ball_velocity = {1, 0};
  ApproachEpisode leaving(task, start, 1);
  while (!leaving.finished()) leaving.step(1);
  EXPECT_EQ(leaving.outcome(), Outcome::kBallLeftRegion);
  EXPECT_GT(leaving.state().ball_position.norm(), task.region_radius);
}

TEST_F(ApproachTaskTest, NoiseComesFromTheEpisodesOwnStream) {
  task.noise.level = 1;
  ApproachState start = quiet_start();
  start.ball_velocity = {0.3, -0.2};
  ApproachEpisode a(task, start, 42);
  ApproachEpisode b(task, start, 42);
  ApproachEpisode c(task, start, 43);
  const Observation exact = observe_exactly(start);
  const Observation seen_a = a.observe();
  const Observation seen_b = b.observe();
  const Observation seen_c = c.observe();
  EXPECT_EQ(seen_a.ball, seen_b.ball);
  EXPECT_EQ(seen_a.ball_velocity, seen_b.ball_velocity);
  EXPECT_NE(seen_a.ball, seen_c.ball);
  EXPECT_NE(seen_a.ball, exact.ball);
  EXPECT_LT((seen_a.ball - exact.ball).norm(), 0.5);
  a.step(0);
  b.step(0);
  EXPECT_EQ(a.state().robot_position, b.state().robot_position);
  task.noise.level = 0;
  ApproachEpisode exact_episode(task, start, 42);
  EXPECT_EQ(exact_episode.observe().ball, exact.ball);
}

TEST_F(ApproachTaskTest, ConfigRoundTripsAndNamesTheFieldAtFault) {
  task.kick_angle = 20;
  task.noise.level = 2;
  const ApproachTaskConfig back = ApproachTaskConfig::from_json(task.to_json(), "test");
  EXPECT_EQ(back.to_json(), task.to_json());
  auto error_of = [](const nlohmann::json& document) {
    try {
      ApproachTaskConfig::from_json(document, "task.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of({{"kick_angel", 20}}), "task.json: kick_angel = 20: unknown key");
  EXPECT_EQ(error_of({{"kick_margin", "wide"}}), "task.json: kick_margin = \"wide\": must be a number");
  EXPECT_EQ(error_of({{"decision_interval", 0.015}}),
            "task.json: decision_interval = 0.015: must be a whole number of physics steps");
  EXPECT_EQ(error_of({{"noise", {{"level", -1}}}}), "task.json: noise.level = -1: must be >= 0");
  EXPECT_EQ(error_of({{"ball_distance_min", 0.3}}),
            "task.json: ball_distance_min = 0.3: must exceed robot_radius + ball_radius + kick_margin");
}

TEST_F(ApproachTaskTest, PredictedMeetingFollowsTheRollingBall) {
  Observation seen;
  seen.ball = {2.0, 0};
  seen.ball_velocity = {0, 1.0};
  seen.target = {2, 10};
  const Observation predicted = predict_meeting(seen, task, 20);
  // the fixed point t = (|ball(t)| - kick distance) / v_max
  const double kick_distance = task.robot_radius + task.ball_radius + task.kick_margin;
  const double t = (predicted.ball.norm() - kick_distance) / task.max_wheel_speed;
  EXPECT_NEAR(predicted.ball.y(), task.ball_time_constant * (1 - std::exp(-t / task.ball_time_constant)), 1e-9);
  EXPECT_NEAR(predicted.ball_velocity.y(), std::exp(-t / task.ball_time_constant), 1e-9);
  EXPECT_EQ(predicted.ball.x(), 2.0);
}

TEST_F(ApproachTaskTest, HandCodedControllerKicksAlmostAlways) {
  const Controller controller = [this](const Observation& o) { return hand_coded_action(o, task); };
  const EvaluationSummary summary = summarise(evaluate_controller(task, controller, 5, 200));
  EXPECT_GE(summary.success_rate, 0.97);
  EXPECT_LT(summary.mean_time_to_kick, 4.0);
  EXPECT_LT(summary.mean_kick_error, task.target_tolerance);
}

}  // namespace
}  // namespace teamtune::learning
