#include "agent/skills.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "agent/field.h"
#include "agent/kick_approach.h"
#include "evaluator/physics_model.h"

namespace teamtune::agent {
namespace {

using evaluator::KickStyle;

constexpr double kPositionGain = 1.6;        // 1/s: desired speed per metre to the target
constexpr double kVelocityGain = 420.0;      // N per m/s of velocity error
constexpr double kStandOff = 0.35;           // m, horizontal distance behind the ball when kicking
constexpr double kLineTolerance = 0.15;      // m beside the kick line still counted as on it
constexpr double kSwingSpeed = 0.8;          // m/s past the waypoint of a swing round the ball
constexpr double kTightSwing = 0.5;          // m behind and beside the ball: the learned kick's swing
constexpr double kInterceptHorizon = 6.0;    // s looked ahead for interception
constexpr double kInterceptStep = 0.05;      // s
constexpr double kGoalieArc = 1.2;           // m in front of the goal centre
constexpr double kGoalieReach = 6.0;         // m: a ball this close to the goalie is his to clear
constexpr double kMarkDistance = 1.5;        // m goal-side of the marked opponent
constexpr double kBlockDistance = 3.0;       // m from the ball towards our goal
constexpr double kDribbleStep = 4.0;         // m per dribble kick

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d unit_or(const Eigen::Vector2d& v, const Eigen::Vector2d& fallback) {
  const double n = v.norm();
  return n > 1e-9 ? Eigen::Vector2d(v / n) : fallback;
}

}  // namespace

Commands Skills::go_to(const Eigen::Vector2d& point, double arrival_speed) const {
  // plan from where we will be when the command takes effect
  const double t = world_.action_time();
  const Eigen::Vector2d offset = point - world_.self_position_at(t);
  const double distance = offset.norm();
  const double max_speed = world_.rolling().terminal_speed();
  const double speed = std::min(max_speed, arrival_speed + kPositionGain * distance);
  const Eigen::Vector2d desired = distance > 1e-6 ? Eigen::Vector2d(offset * (speed / distance)) : Eigen::Vector2d::Zero();
  return drive_at(desired);
}

Commands Skills::stop_from(const Eigen::Vector2d& offset, const Eigen::Vector2d& velocity, double horizon,
                           const Eigen::Vector2d& point_velocity) const {
  // Two constant forces F1, F2 held `horizon` h each, the rolling model relative to the
  // point (velocities less point_velocity, which the point keeps)
  //   v(h) = u + (v0 - u) E,  x(h) = x0 + u (h - k) + (v0 - u) k,  u = F / R,
  //   E = e^(-h / tau), k = tau (1 - E),
  // with x(2h) = 0 and v(2h) = 0 solved for the first terminal velocity u1.
  const evaluator::model::Rolling& rolling = world_.rolling();
  const double e = std::exp(-horizon / rolling.tau);
  const double k = rolling.tau * (1 - e);
  const double c = k - e * (horizon - k) / (1 - e);
  const Eigen::Vector2d relative = velocity - point_velocity;
  const Eigen::Vector2d terminal =
      point_velocity - (offset + relative * (k + c * e)) / ((horizon - k) + c * (1 - e));
  Eigen::Vector2d force = rolling.resistance * terminal;
  const double norm = force.norm();
  if (norm > evaluator::model::kMaxDriveForce) force *= evaluator::model::kMaxDriveForce / norm;
  Commands commands;
  commands.set_drive({force.x() / evaluator::model::kForcePerDrive, force.y() / evaluator::model::kForcePerDrive, 0});
  return commands;
}

Commands Skills::drive_at(const Eigen::Vector2d& desired) const {
  const Eigen::Vector2d velocity = world_.self_velocity_at(world_.action_time());
  Eigen::Vector2d force = world_.rolling().resistance * desired + kVelocityGain * (desired - velocity);
  const double norm = force.norm();
  if (norm > evaluator::model::kMaxDriveForce) force *= evaluator::model::kMaxDriveForce / norm;
  Commands commands;
  commands.set_drive({force.x() / evaluator::model::kForcePerDrive, force.y() / evaluator::model::kForcePerDrive, 0});
  return commands;
}

double Skills::time_to_reach(const Eigen::Vector2d& point) const {
  const double t = world_.action_time();
  const Eigen::Vector2d offset = point - world_.self_position_at(t);
  const double distance = offset.norm();
  const double vmax = world_.rolling().terminal_speed();
  const double tau = world_.rolling().tau;
  const double along = distance > 1e-9 ? world_.self_velocity_at(t).dot(offset) / distance : 0.0;
  // accelerating from `along` to vmax with time constant tau: the lag costs tau (1 - along/vmax)
  return distance / vmax + tau * std::clamp(1.0 - along / vmax, 0.0, 2.0);
}

InterceptPlan Skills::plan_intercept() const {
  InterceptPlan plan;
  const double start = world_.action_time();
  const double reach =
      evaluator::model::ball_reach(world_.game().field.player_radius, world_.game().field.ball_radius);
  for (double dt = 0; dt <= kInterceptHorizon; dt += kInterceptStep) {
    const Eigen::Vector3d ball = world_.ball_position_at(start + dt);
    // a ball in the air is met where it comes down; meanwhile it cannot be played
    if (ball.z() > world_.game().field.ball_radius + 0.3) continue;
    const Eigen::Vector2d point = ball.head<2>();
    const double needed = std::max(0.0, time_to_reach(point) - reach / world_.rolling().terminal_speed());
    if (needed <= dt) {
      plan = {true, start + dt, point};
      return plan;
    }
  }
  plan.point = world_.ball_position_at(start + kInterceptHorizon).head<2>();
  plan.time = start + kInterceptHorizon;
  return plan;
}

Commands Skills::intercept() const {
  const InterceptPlan plan = plan_intercept();
  // arrive with some speed: the ball is met, not waited for
  return go_to(plan.point, plan.reachable ? 0.5 : 0.0);
}

KickChoice Skills::choose_kick(double distance, KickStyle style) const {
  switch (style) {
    case KickStyle::kShot: return kicks_.strongest(0.0);
    case KickStyle::kClear: return kicks_.strongest(30.0);
    case KickStyle::kPass: break;
  }
  // the pace the prediction models (evaluator/physics_model.h)
  return kicks_.for_distance(evaluator::model::pass_rest(distance));
}

Commands Skills::kick_to(const Eigen::Vector2d& target, KickStyle style) const {
  const GameState& game = world_.game();
  const double t = world_.action_time();
  const Eigen::Vector2d self = world_.self_position_at(t);
  Eigen::Vector3d ball3 = world_.ball_position_at(t);
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();  // ours at the action time: only the learned kick stops by it
  if (approach_ != nullptr) {
    // the learned kick: the ball relative to us, and our velocity, as the sightings of the
    // ball show them (docs/LEARNING.md, "The learned kick")
    const WorldModel::SeenBall seen = world_.ball_as_seen_at(t);
    if (seen.fresh) {
      ball3.head<2>() = self + seen.relative;
      velocity = seen.self_velocity;
    } else {
      velocity = world_.self_velocity_at(t);
    }
  }
  const Eigen::Vector2d ball = ball3.head<2>();
  const Eigen::Vector2d to_target = target - ball;
  const double distance = to_target.norm();
  const Eigen::Vector2d direction = unit_or(to_target, Eigen::Vector2d::UnitX());
  const Eigen::Vector2d from_ball = self - ball;
  const double along = from_ball.dot(direction);  // negative: behind the ball
  const double beside = cross(direction, from_ball);

  // kick when the ball is in reach and player->ball points at the target closely enough
  const double centre_distance = std::hypot(from_ball.norm(), ball3.z() - game.field.player_radius);
  const double reach = game.field.player_radius + game.field.ball_radius + game.kick_margin;
  const double tolerance = std::clamp(std::atan2(0.8, distance), 1.5 * std::numbers::pi / 180, 12 * std::numbers::pi / 180);
  const double misalignment = std::abs(std::atan2(beside, -along));
  Commands commands;
  if (centre_distance < reach - 0.005 && along < 0 && misalignment < tolerance) {
    const KickChoice kick = choose_kick(distance, style);
    commands.set_kick(kick.vertical_angle, kick.power);
    // keep still while the kick takes effect
    Commands hold = go_to(self);
    commands.set_drive(hold.drive);
    return commands;
  }

  // approach: from behind the ball onto the kick line, going round the ball when needed
  const Eigen::Vector2d side = Eigen::Vector2d(-direction.y(), direction.x()) * (beside >= 0 ? 1.0 : -1.0);
  Eigen::Vector2d waypoint;
  double speed = 0;
  if (approach_ != nullptr) {
    // the learned kick's plan, which stops in a few cycles: from anywhere behind the ball
    // straight to the kick spot; from beside or in front, round the ball closer than the
    // hand-coded swing (docs/LEARNING.md, "The learned kick")
    if (along < -0.05) {
      waypoint = ball - direction * kStandOff;
    } else {
      waypoint = ball + (side - direction) * kTightSwing;
      speed = kSwingSpeed;
    }
  } else if (along < -0.05 && std::abs(beside) < kLineTolerance) {
    waypoint = ball - direction * kStandOff;  // on the line: close in and stop
  } else if (along < -0.05) {
    waypoint = ball - direction * (kStandOff + 0.4);  // behind: get onto the line first
  } else {
    // beside or in front: swing round at a safe distance
    waypoint = ball - direction * 0.6 + side * 0.8;
    speed = kSwingSpeed;
  }
  // a moving ball: aim where it will be when we arrive
  const Eigen::Vector2d ball_velocity = world_.ball_velocity_at(t);
  const Eigen::Vector2d lead = ball_velocity * std::min(0.5, time_to_reach(waypoint));
  waypoint += lead;
  if (approach_ != nullptr) {
    const ApproachPlan plan = refined_approach({waypoint, speed, kStopHorizon}, ball + lead,
                                               approach_->act(kick_features(world_, target), world_));
    if (plan.speed > 0) return go_to(plan.waypoint, plan.speed);
    // the spot moves with the ball: no lead, its velocity instead
    return stop_from(self - (plan.waypoint - lead), velocity, plan.horizon, ball_velocity);
  }
  commands = go_to(waypoint, speed);
  return commands;
}

Commands Skills::dribble(const Eigen::Vector2d& direction) const {
  const Eigen::Vector2d ball = world_.ball_position_at(world_.action_time()).head<2>();
  const Eigen::Vector2d target = ball + unit_or(direction, Eigen::Vector2d::UnitX()) * kDribbleStep;
  return kick_to(target, KickStyle::kPass);
}

Commands Skills::receive(const Eigen::Vector2d& point) const {
  const InterceptPlan plan = plan_intercept();
  // the pass is ours once it comes within two metres of where we wait
  if (plan.reachable && (plan.point - point).norm() < 2.0 && plan.time - world_.action_time() < 2.5) {
    return go_to(plan.point, 0.3);
  }
  return go_to(point);
}

Commands Skills::mark(int opponent_unum) const {
  const PlayerEstimate& opponent = world_.opponent(opponent_unum);
  if (!opponent.known) return block();
  const Eigen::Vector2d where = opponent.position_at(world_.action_time(), 0.5);
  const Eigen::Vector2d to_goal = unit_or(own_goal_centre(world_.game()) - where, -Eigen::Vector2d::UnitX());
  return go_to(where + to_goal * kMarkDistance);
}

Commands Skills::block() const {
  const Eigen::Vector2d ball = world_.ball_position_at(world_.action_time()).head<2>();
  const Eigen::Vector2d goal = own_goal_centre(world_.game());
  const Eigen::Vector2d to_goal = goal - ball;
  const double d = to_goal.norm();
  return go_to(ball + unit_or(to_goal, -Eigen::Vector2d::UnitX()) * std::min(kBlockDistance, 0.5 * d));
}

Commands Skills::goalie() const {
  const GameState& game = world_.game();
  const double t = world_.action_time();
  const Eigen::Vector2d goal = own_goal_centre(game);
  const Eigen::Vector2d ball = world_.ball_position_at(t).head<2>();
  const Eigen::Vector2d self = world_.self_position_at(t);
  // near ball in our area: get it away, towards the side it is on and upfield
  const bool in_area = ball.x() < goal.x() + game.field.penalty_area_depth && std::abs(ball.y()) < game.field.penalty_area_width / 2;
  if (in_area && (ball - self).norm() < kGoalieReach) {
    const Eigen::Vector2d away(ball.x() + 30.0, ball.y() + (ball.y() >= 0 ? 12.0 : -12.0));
    return kick_to(away, KickStyle::kClear);
  }
  // between ball and goal centre, on an arc just in front of the line, within the posts
  const Eigen::Vector2d towards = unit_or(ball - goal, Eigen::Vector2d::UnitX());
  Eigen::Vector2d spot = goal + towards * kGoalieArc;
  const double post = game.field.goal_width / 2 - game.field.player_radius;
  spot.y() = std::clamp(spot.y(), -post, post);
  spot.x() = std::max(spot.x(), goal.x() + game.field.player_radius + 0.05);
  return go_to(spot);
}

}  // namespace teamtune::agent
