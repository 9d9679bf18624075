#include "agent/kick_approach.h"

#include <algorithm>
#include <cmath>
#include <numbers>


namespace teamtune::agent {
namespace {

constexpr double kGapScale = 1.0;        // m, the gap feature's half point
constexpr double kBallSpeedScale = 5.0;  // m/s per feature unit of the ball's velocity

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d unit_or(const Eigen::Vector2d& v, const Eigen::Vector2d& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Eigen::Vector2d(v / n) : fallback;
}

// Where the ball and the kick line are when the player can be there: the ball's predicted
// position after the time the player needs to drive to it at top speed (two fixed-point
// steps of that time), as of the action time.
struct KickLine {
  double time = 0;                    // s, when the player can meet the ball
  Eigen::Vector2d ball;               // m, the ball then
  Eigen::Vector2d ball_velocity;      // m/s
  Eigen::Vector2d direction;          // unit, the ball -> target direction from there
  Eigen::Vector2d self;               // m, the player at the action time
  Eigen::Vector2d self_velocity;      // m/s
  double reach = 0;                   // m, the largest centre distance a kick works from
  double top_speed = 0;               // m/s
};

KickLine kick_line(const WorldModel& world, const Eigen::Vector2d& target) {
  const GameState& game = world.game();
  KickLine line;
  const double t = world.action_time();
  line.self = world.self_position_at(t);
  line.self_velocity = world.self_velocity_at(t);
  line.reach = game.field.player_radius + game.field.ball_radius + game.kick_margin;
  line.top_speed = world.rolling().terminal_speed();
  double ahead = 0;
  for (int step = 0; step < 2; ++step) {
    const Eigen::Vector2d ball = world.ball_position_at(t + ahead).head<2>();
    ahead = std::max(0.0, (ball - line.self).norm() - line.reach) / line.top_speed;
  }
  line.time = t + ahead;
  line.ball = world.ball_position_at(line.time).head<2>();
  line.ball_velocity = world.ball_velocity_at(line.time);
  line.direction = unit_or(target - line.ball, Eigen::Vector2d::UnitX());
  return line;
}

}  // namespace

KickFeatures kick_features(const WorldModel& world, const Eigen::Vector2d& target) {
  const GameState& game = world.game();
  const KickLine line = kick_line(world, target);
  const Eigen::Vector2d from_ball = line.self - line.ball;
  const double distance = from_ball.norm();
  const double gap = std::max(0.0, distance - game.field.player_radius - game.field.ball_radius);
  const Eigen::Vector2d behind = -line.direction;
  const double beta = std::atan2(cross(behind, from_ball), behind.dot(from_ball));
  const Eigen::Vector2d towards = unit_or(-from_ball, line.direction);
  const Eigen::Vector2d across(-towards.y(), towards.x());
  const Eigen::Vector2d side(-line.direction.y(), line.direction.x());
  const auto ball_feature = [](double v) { return std::clamp(v / kBallSpeedScale, -1.0, 1.0); };
  return {gap / (gap + kGapScale),
          beta / std::numbers::pi,
          line.self_velocity.dot(towards) / line.top_speed,
          line.self_velocity.dot(across) / line.top_speed,
          ball_feature(line.ball_velocity.dot(line.direction)),
          ball_feature(line.ball_velocity.dot(side))};
}

ApproachPlan refined_approach(const ApproachPlan& plan, const Eigen::Vector2d& ball, const KickAction& action) {
  const double turn = plan.speed > 0 ? std::clamp(action[0], -1.0, 1.0) * std::numbers::pi / 4 : 0.0;
  const Eigen::Vector2d offset = plan.waypoint - ball;
  const Eigen::Vector2d turned(std::cos(turn) * offset.x() - std::sin(turn) * offset.y(),
                               std::sin(turn) * offset.x() + std::cos(turn) * offset.y());
  return {ball + turned, plan.speed, plan.horizon * std::exp2(0.5 * std::clamp(action[1], -1.0, 1.0))};
}

double kick_shaping_potential(const KickFeatures& features, const WorldModel& world) {
  const GameState& game = world.game();
  const double reach = game.field.player_radius + game.field.ball_radius + game.kick_margin;
  const double gap = kGapScale * features[0] / std::max(1e-9, 1.0 - features[0]);
  return -(gap + reach * std::numbers::pi * std::abs(features[1])) / world.rolling().terminal_speed();
}

}  // namespace teamtune::agent
