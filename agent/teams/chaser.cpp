#include "agent/teams/chaser.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "agent/field.h"
#include "evaluator/formation.h"

namespace teamtune::agent {
namespace {

// A sphere rolling without slip under drag: 1.4 m dv/dt = F - 260 v (docs/SIMULATOR.md).
constexpr double kMaxDriveForce = 420.0;       // N
constexpr double kResistancePerSpeed = 260.0;  // N per m/s
constexpr double kSpeedTimeConstant = 0.404;   // s
constexpr double kVelocityGain = 250.0;        // N per m/s of velocity error
constexpr double kForcePerDrivePower = 4.2;    // N per drive unit
constexpr double kBallDragTime = 2.0;          // s, rolling-ball speed time constant
constexpr double kKickAlignment = 35.0 * std::numbers::pi / 180.0;  // rad
constexpr double kKickSlack = 0.04;            // m: a kick out of reach is ignored, so try early
constexpr double kVelocitySmoothing = 0.6;     // weight of the newest difference
constexpr double kPersonalSpace = 4.0;         // m kept from teammates unless at the ball
constexpr double kLobDistance = 18.0;          // m from goal beyond which kicks are lobbed
constexpr double kLobAngle = 30.0;             // deg
constexpr double kPostClearance = 0.8;         // m inside the post that shots aim at

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

bool ChaserAgent::observe(const Percept& percept, View& view) {
  const Vision& vision = percept.vision;
  if (!vision.ball_seen) return false;
  const Eigen::Vector3d ball = to_cartesian(vision.ball);
  view.ball = ball.head<2>();
  view.ball_height = ball.z();
  // a goal as seen: the mean of its two posts, else from the other flags' mean position
  Eigen::Vector2d self_sum = Eigen::Vector2d::Zero();
  int flags = 0;
  for (int i = 0; i < kFlagCount; ++i) {
    if (!vision.flag_seen[i]) continue;
    self_sum += flag_position(static_cast<Flag>(i), percept.game.field) - to_cartesian(vision.flags[i]).head<2>();
    ++flags;
  }
  if (flags == 0) return false;
  const Eigen::Vector2d self = self_sum / flags;
  auto goal_seen = [&](Flag right_post, Flag left_post, const Eigen::Vector2d& centre) -> Eigen::Vector2d {
    const auto r = static_cast<int>(right_post);
    const auto l = static_cast<int>(left_post);
    if (vision.flag_seen[r] && vision.flag_seen[l]) {
      return 0.5 * (to_cartesian(vision.flags[r]) + to_cartesian(vision.flags[l])).head<2>();
    }
    return centre - self;
  };
  view.opponent_goal = goal_seen(Flag::kOppGoalPostRight, Flag::kOppGoalPostLeft, opponent_goal_centre(percept.game));
  view.own_goal = goal_seen(Flag::kOwnGoalPostRight, Flag::kOwnGoalPostLeft, own_goal_centre(percept.game));
  view.teammate_count = 0;
  view.opponent_goalie_seen = false;
  for (int i = 0; i < vision.player_count; ++i) {
    const PlayerSighting& seen = vision.players[i];
    const Eigen::Vector2d where = to_cartesian(seen.where).head<2>();
    if (seen.teammate && view.teammate_count < kMaxPlayersPerTeam) view.teammates[view.teammate_count++] = where;
    if (!seen.teammate && seen.unum == 1) {
      view.opponent_goalie_seen = true;
      view.opponent_goalie = where;
    }
  }

  const double dt = vision.taken_at - seen_at_;
  if (seen_ && dt > 0 && dt < 1.0) {
    ball_velocity_ += kVelocitySmoothing * ((view.ball - last_ball_) / dt - ball_velocity_);
  } else {
    ball_velocity_.setZero();
  }
  last_ball_ = view.ball;
  seen_at_ = vision.taken_at;
  seen_ = true;
  return true;
}

Commands ChaserAgent::think(const Percept& percept) {
  const GameState& game = percept.game;
  if (game.play_mode == PlayMode::kBeforeKickOff) {
    Commands commands;
    commands.set_beam(evaluator::kick_off_position(game.unum, game.field));
    commands.set_drive(Eigen::Vector3d::Zero());
    seen_ = false;
    velocity_.setZero();
    drive_force_.setZero();
    return commands;
  }
  // own velocity: the previous drive acting for one more percept interval
  const double terminal_scale = 1.0 / kResistancePerSpeed;
  const Eigen::Vector2d terminal = drive_force_ * terminal_scale;
  velocity_ = terminal + (velocity_ - terminal) * std::exp(-0.2 / kSpeedTimeConstant);

  View view;
  if (!observe(percept, view)) return {};
  // predict the ball, relative to us, to the moment this cycle's command takes effect
  const double horizon = (game.time - seen_at_) + game.action_latency;
  const double ball_decay = kBallDragTime * (1.0 - std::exp(-horizon / kBallDragTime));
  const Eigen::Vector2d ball = view.ball + ball_velocity_ * ball_decay;
  Commands commands = game.unum == 1 ? goalie(game, view, ball) : field_player(game, view, ball);
  if (commands.has_drive) drive_force_ = commands.drive.head<2>() * kForcePerDrivePower;
  return commands;
}

Eigen::Vector2d ChaserAgent::teammate_repulsion(const View& view) {
  Eigen::Vector2d push = Eigen::Vector2d::Zero();
  for (int i = 0; i < view.teammate_count; ++i) {
    const Eigen::Vector2d& mate = view.teammates[i];
    const double distance = mate.norm();
    if (distance < kPersonalSpace && distance > 1e-6) push -= mate / distance * (kPersonalSpace - distance) * 2.0;
  }
  return push;
}

Eigen::Vector3d ChaserAgent::drive_towards(const Eigen::Vector2d& target, const Eigen::Vector2d& extra) const {
  const double distance = target.norm();
  const double max_speed = kMaxDriveForce / kResistancePerSpeed;
  const double speed = std::min(max_speed, 1.5 * distance);
  Eigen::Vector2d desired = distance > 1e-9 ? Eigen::Vector2d(target * (speed / distance)) : Eigen::Vector2d::Zero();
  desired += extra;
  Eigen::Vector2d force = kResistancePerSpeed * desired + kVelocityGain * (desired - velocity_);
  if (force.norm() > kMaxDriveForce) force *= kMaxDriveForce / force.norm();
  return {force.x() / kForcePerDrivePower, force.y() / kForcePerDrivePower, 0};
}

Commands ChaserAgent::field_player(const GameState& game, const View& view, const Eigen::Vector2d& ball) const {
  Commands commands;
  // aim inside the post on the side away from their goalie
  Eigen::Vector2d aim = view.opponent_goal;
  if (view.opponent_goalie_seen) {
    const double away = view.opponent_goalie.y() > view.opponent_goal.y() ? -1.0 : 1.0;
    aim.y() += away * (game.field.goal_width / 2 - kPostClearance);
  }
  const Eigen::Vector2d to_goal = aim - ball;
  const Eigen::Vector2d direction = to_goal.norm() > 1e-9 ? Eigen::Vector2d(to_goal.normalized()) : Eigen::Vector2d::UnitX();
  // kickable is a 3-D centre distance, and the ball's centre lies lower than ours
  const double reach = game.field.player_radius + game.field.ball_radius + game.kick_margin;
  const double distance = ball.norm();
  const double centre_distance = std::hypot(distance, view.ball_height);

  // kick when the ball is in reach and player->ball points at the goal: lobbed over
  // the crowd from afar, flat near the goal (it is only 0.5 m high)
  const double misalignment = std::abs(std::atan2(cross(direction, ball), direction.dot(ball)));
  if (centre_distance < reach + kKickSlack && misalignment < kKickAlignment) {
    commands.set_kick(to_goal.norm() > kLobDistance ? kLobAngle : 0.0, 100);
  }

  // approach from behind the ball to a stop within kicking distance, going round the
  // ball when on the wrong side of it
  const Eigen::Vector2d from_ball = -ball;
  const double along = from_ball.dot(direction);
  const double beside = cross(direction, from_ball);
  const double stand_off = std::sqrt(std::max(
      0.0, std::pow(game.field.player_radius + game.field.ball_radius + 0.5 * game.kick_margin, 2) - view.ball_height * view.ball_height));
  Eigen::Vector2d target;
  if (along < -0.2 && std::abs(beside) < 0.2) {
    target = ball - direction * stand_off;
  } else if (along < 0) {
    target = ball - direction * (stand_off + 0.3);
  } else {
    const Eigen::Vector2d side(-direction.y(), direction.x());
    target = ball - direction * 0.7 + side * (beside >= 0 ? 0.7 : -0.7);
  }
  // the player at the ball goes straight in; the others keep their distance from teammates
  const Eigen::Vector2d push = distance < 1.0 ? Eigen::Vector2d::Zero() : teammate_repulsion(view);
  commands.set_drive(drive_towards(target, push));
  return commands;
}

Commands ChaserAgent::goalie(const GameState& game, const View& view, const Eigen::Vector2d& ball) const {
  Commands commands;
  const double post = game.field.goal_width / 2 - game.field.player_radius;
  const Eigen::Vector2d on_line(game.field.player_radius + 0.1, std::clamp(ball.y() - view.own_goal.y(), -post, post));
  const Eigen::Vector2d target = view.own_goal + on_line;
  const double reach = game.field.player_radius + game.field.ball_radius + game.kick_margin;
  if (std::hypot(ball.norm(), view.ball_height) < reach + kKickSlack && ball.x() > 0) commands.set_kick(20, 100);
  commands.set_drive(drive_towards(target, Eigen::Vector2d::Zero()));
  return commands;
}

}  // namespace teamtune::agent
