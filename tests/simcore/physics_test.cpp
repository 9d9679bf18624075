// Physics against analytic expectations (docs/SIMULATOR.md).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "simcore/physics.h"
#include "tests/simcore/scene.h"

namespace teamtune::simcore {
namespace {

using testing::park_everyone;
using testing::passive_match;
using testing::ScriptedAgent;
using testing::step_seconds;

class PhysicsTest : public ::testing::Test {
 protected:
  MatchConfig config_;
  Field field_;
};

// A sphere rolling without slip: (m + I/r^2) dv/dt = -c v, I = 2/5 m r^2,
// so v(t) = v0 exp(-t / tau) with tau = 1.4 m / c (about 2.0 s for the ball).
TEST_F(PhysicsTest, RollingBallSlowsAsTheDragModelPredicts) {
  Physics physics(config_, field_, 1);
  const double r = config_.ball.radius;
  const double v0 = 5.0;
  physics.set_position(kBallBody, {0, 0, r});
  physics.set_velocity(kBallBody, {v0, 0, 0}, {0, v0 / r, 0});
  const double tau = 1.4 * field_.ball_mass / config_.ball.drag;
  double t = 0;
  for (int step = 1; step <= 300; ++step) {
    physics.step(config_.physics.step);
    t += config_.physics.step;
    if (step % 50 != 0) continue;
    const double expected = v0 * std::exp(-t / tau);
    // tolerance 1 %: the contact's softness (ERP/CFM) is the only departure from the model
    EXPECT_NEAR(physics.velocity(kBallBody).x(), expected, 0.01 * expected) << "t = " << t;
    EXPECT_NEAR(physics.position(kBallBody).x(), v0 * tau * (1 - std::exp(-t / tau)), 0.01 * v0 * t);
    EXPECT_NEAR(physics.position(kBallBody).z(), r, 0.005);
  }
}

// Full drive: 1.4 m dv/dt = F - (c + k / r^2) v, terminal speed F / (c + k / r^2).
TEST_F(PhysicsTest, FullDriveReachesTheRollingTerminalSpeedAndStaysOnTheGround) {
  Physics physics(config_, field_, 1);
  const double r = config_.player.radius;
  const int body = player_body(0);
  physics.set_position(body, {0, 10, r});
  const double force = config_.drive.max_power * config_.drive.force_factor;
  const double resistance = config_.player.drag + config_.player.angular_drag / (r * r);
  const double terminal = force / resistance;
  const double tau = 1.4 * config_.player.mass / resistance;
  double max_height = 0;
  for (int step = 1; step <= 500; ++step) {
    // upward force too: 420 N is less than the 736 N weight
    physics.add_force(body, {force / std::sqrt(2.0), 0, force / std::sqrt(2.0)});
    physics.step(config_.physics.step);
    max_height = std::max(max_height, physics.position(body).z());
  }
  // with a slanted force the horizontal part is force / sqrt 2
  EXPECT_NEAR(physics.velocity(body).x(), terminal / std::sqrt(2.0), 0.01 * terminal);
  EXPECT_LT(max_height, r + config_.drive.ground_tolerance);

  Physics flat(config_, field_, 1);
  flat.set_position(body, {0, 10, r});
  double speed_at_tau = 0;
  for (int step = 1; step <= 500; ++step) {
    flat.add_force(body, {force, 0, 0});
    flat.step(config_.physics.step);
    if (step == static_cast<int>(std::lround(tau / config_.physics.step))) speed_at_tau = flat.velocity(body).x();
  }
  EXPECT_NEAR(flat.velocity(body).x(), terminal, 0.01 * terminal);
  EXPECT_NEAR(terminal, 1.616, 0.001);  // the figure docs/SIMULATOR.md states
  EXPECT_NEAR(speed_at_tau, terminal * (1 - std::exp(-1.0)), 0.02 * terminal);
}

TEST_F(PhysicsTest, PlayerSpeedIsCappedAtMaxSpeed) {
  Physics physics(config_, field_, 1);
  const int body = player_body(0);
  physics.set_position(body, {0, 10, 2.0});
  physics.set_velocity(body, {30, 0, 0}, {0, 0, 0});
  physics.step(config_.physics.step);
  EXPECT_LE(physics.velocity(body).norm(), config_.player.max_speed + 1e-9);
}

// A scene: one left player beside the ball, kicking at every percept.
struct KickScene {
  std::unique_ptr<Match> match;
  Eigen::Vector3d ball_start;
};

// `distance` is between the centres in 3-D: the ball's centre lies 0.109 m lower.
KickScene kick_scene(const MatchConfig& config, std::uint64_t seed, double distance, double angle,
                     double vertical_angle, double power) {
  auto kicker = std::make_unique<ScriptedAgent>([=](const agent::Percept&) {
    agent::Commands commands;
    commands.set_kick(vertical_angle, power);
    return commands;
  });
  KickScene scene{passive_match(config, seed, std::move(kicker)), {0, 0, config.ball.radius}};
  Match& match = *scene.match;
  match.set_mode(GameMode::kPlayOn, Side::kLeft);
  park_everyone(match);
  match.place_ball(scene.ball_start);
  const double drop = config.player.radius - config.ball.radius;
  const double horizontal = std::sqrt(distance * distance - drop * drop);
  match.place_player(Side::kLeft, 1, {-horizontal * std::cos(angle), -horizontal * std::sin(angle)});
  return scene;
}

TEST_F(PhysicsTest, FullPowerFlatKickGivesTenToSeventeenMetresPerSecond) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    KickScene scene = kick_scene(config_, seed, 0.36, 0.0, 0.0, 100);
    double max_speed = 0;
    for (int step = 0; step < 100; ++step) {
      scene.match->step();
      max_speed = std::max(max_speed, scene.match->physics().velocity(kBallBody).head<2>().norm());
    }
    EXPECT_GE(max_speed, 10.0) << "seed " << seed;
    EXPECT_LE(max_speed, 17.0) << "seed " << seed;
    EXPECT_EQ(scene.match->state().tally.teams[0].kicks, 1) << "one kick: no re-kick while it pushes";
  }
}

TEST_F(PhysicsTest, NoKickBeyondTheKickableDistance) {
  const double reach = config_.player.radius + config_.ball.radius + config_.kick.margin;
  ASSERT_NEAR(reach, 0.401, 1e-12);
  KickScene far = kick_scene(config_, 3, reach + 0.005, 0.0, 0.0, 100);
  step_seconds(*far.match, 1.0);
  EXPECT_EQ(far.match->state().tally.teams[0].kicks, 0);
  EXPECT_LT(far.match->physics().velocity(kBallBody).norm(), 1e-6);

  KickScene near = kick_scene(config_, 3, reach - 0.005, 0.0, 0.0, 100);
  step_seconds(*near.match, 1.0);
  EXPECT_EQ(near.match->state().tally.teams[0].kicks, 1);
  EXPECT_GT(near.match->physics().velocity(kBallBody).norm(), 1.0);
}

TEST_F(PhysicsTest, KickDirectionIsThePlayerToBallDirectionWithinItsNoise) {
  const double sigma = config_.kick.direction_sigma;
  double sum = 0;
  double sum_sq = 0;
  const int trials = 40;
  for (int trial = 0; trial < trials; ++trial) {
    const double angle = -2.5 + 0.125 * trial;  // all around the ball
    KickScene scene = kick_scene(config_, 100 + trial, 0.36, angle, 0.0, 60);
    step_seconds(*scene.match, 0.6);
    const Eigen::Vector3d moved = scene.match->physics().position(kBallBody) - scene.ball_start;
    ASSERT_GT(moved.head<2>().norm(), 0.5);
    const double error = std::remainder(std::atan2(moved.y(), moved.x()) - angle, 2 * std::numbers::pi);
    EXPECT_LT(std::abs(error), 5 * sigma) << "angle " << angle;
    sum += error;
    sum_sq += error * error;
  }
  const double mean = sum / trials;
  const double sd = std::sqrt(sum_sq / trials - mean * mean);
  EXPECT_LT(std::abs(mean), 3 * sigma / std::sqrt(trials));
  EXPECT_GT(sd, 0.6 * sigma);
  EXPECT_LT(sd, 1.4 * sigma);
}

TEST_F(PhysicsTest, LoftedKickLeavesTheGroundAtRoughlyItsVerticalAngle) {
  KickScene scene = kick_scene(config_, 5, 0.36, 0.0, 30.0, 100);
  double max_height = 0;
  for (int step = 0; step < 200; ++step) {
    scene.match->step();
    max_height = std::max(max_height, scene.match->physics().position(kBallBody).z());
  }
  // v ~ 16 m/s at 30 degrees: apex (v sin 30)^2 / 2g ~ 3 m, less with drag
  EXPECT_GT(max_height, 1.5);
  EXPECT_LT(max_height, 5.0);
}

TEST_F(PhysicsTest, BatteryDrainsWithDriveForce) {
  auto driver = std::make_unique<ScriptedAgent>([](const agent::Percept&) {
    agent::Commands commands;
    commands.set_drive({100, 0, 0});
    return commands;
  });
  auto match = passive_match(config_, 9, std::move(driver));
  match->set_mode(GameMode::kPlayOn, Side::kLeft);
  park_everyone(*match);
  step_seconds(*match, 10.0);
  // 420 N for (10 s - latency and first percept) at 1/432000 per step
  const double drained = config_.player.battery - match->state().players[0].battery;
  const double per_second = 420.0 / config_.player.consumption / config_.physics.step;
  EXPECT_GT(drained, 9.5 * per_second * 0.98);
  EXPECT_LT(drained, 10.0 * per_second * 1.02);
}

// Drag beyond MatchConfig::check's limit (set here without the check) grows the spin
// every step; the step refuses to go on long before ODE's own assertion would abort.
TEST_F(PhysicsTest, DivergingSpinStopsTheStepWithAnErrorInsteadOfAnAbort) {
  config_.ball.angular_drag = 5;  // 24 times the limit of the default ball
  Physics physics(config_, field_, 1);
  physics.set_position(kBallBody, {0, 0, 5});
  physics.set_velocity(kBallBody, {0, 0, 0}, {0, 10, 0});
  int steps = 0;
  try {
    for (; steps < 1000; ++steps) physics.step(config_.physics.step);
    FAIL() << "1000 steps without an error; spin " << physics.angular_velocity(kBallBody).norm();
  } catch (const PhysicsDiverged& e) {
    EXPECT_NE(std::string(e.what()).find("the ball spins at"), std::string::npos) << e.what();
    EXPECT_LT(steps, 10);  // |1 - 23.6|^4 times 10 rad/s passes 1e5
  }
}

// At the limit the drag stops the spin within one step and the ball stays finite.
TEST_F(PhysicsTest, DragAtTheLimitOfTheConfigCheckStopsTheSpinAndStaysFinite) {
  const double inertia = 0.4 * field_.ball_mass * config_.ball.radius * config_.ball.radius;
  config_.ball.angular_drag = inertia / config_.physics.step;
  config_.check("test");
  Physics physics(config_, field_, 1);
  physics.set_position(kBallBody, {0, 0, 5});
  physics.set_velocity(kBallBody, {0, 0, 0}, {0, 10, 0});
  for (int step = 0; step < 1000; ++step) physics.step(config_.physics.step);
  EXPECT_LT(physics.angular_velocity(kBallBody).norm(), 1e-9);
}

}  // namespace
}  // namespace teamtune::simcore
