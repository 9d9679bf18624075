// The agent's skills (Mainz Rolling Brains team description, RoboCup 2005, §3): each
// turns a goal and the newest world model into this cycle's commands. They keep no state:
// the executor calls one every cycle (least commitment), so each plan is remade from the
// latest information.
#pragma once

#include <Eigen/Core>

#include "agent/commands.h"
#include "agent/kick_model.h"
#include "agent/world_model.h"
#include "evaluator/individual_action.h"

namespace teamtune::agent {

struct InterceptPlan {
  bool reachable = false;
  double time = 0;                               // s, when we meet the ball
  Eigen::Vector2d point = Eigen::Vector2d::Zero();  // m, where
};

class KickApproach;

class Skills {
 public:
  // `approach`: who drives kick_to's approach (docs/LEARNING.md, "The learned kick"); none:
  // the hand-coded waypoints.
  explicit Skills(const WorldModel& world, const KickModel& kicks = KickModel::calibrated(),
                  KickApproach* approach = nullptr)
      : world_(world), kicks_(kicks), approach_(approach) {}

  // Drive to `point`, arriving at rest (or passing through at `arrival_speed` m/s); the
  // speed asked for falls by 1.6 m/s per metre nearer to it.
  Commands go_to(const Eigen::Vector2d& point, double arrival_speed = 0) const;
  // The hold of one command: a vision interval (s).
  static constexpr double kStopHorizon = 0.2;
  // Drive so as to be at a point, moving with it at its `point_velocity`, after two
  // commands held `horizon` s each, as the rolling model predicts from `offset` (our
  // position minus the point's) and our `velocity` at the action time (a two-step deadbeat
  // plan, made again every cycle), within the drive's force limit. Where go_to's gain slows
  // down a metre before the point and crawls the last decimetres, this arrives in a few
  // cycles.
  Commands stop_from(const Eigen::Vector2d& offset, const Eigen::Vector2d& velocity, double horizon = kStopHorizon,
                     const Eigen::Vector2d& point_velocity = Eigen::Vector2d::Zero()) const;
  // Drive so as to move at `velocity` (m/s), within the drive's force limit.
  Commands drive_at(const Eigen::Vector2d& velocity) const;
  // The earliest point on the ball's predicted path we can reach in time.
  InterceptPlan plan_intercept() const;
  Commands intercept() const;
  // Approach the ball so that player->ball points at `target`, then kick it there.
  Commands kick_to(const Eigen::Vector2d& target, evaluator::KickStyle style) const;
  // Short kicks along `direction` (a unit vector).
  Commands dribble(const Eigen::Vector2d& direction) const;
  // Wait at `point`, taking the ball when it comes near.
  Commands receive(const Eigen::Vector2d& point) const;
  // Stand goal-side of an opponent, between it and our goal.
  Commands mark(int opponent_unum) const;
  // Stand between the ball and our goal.
  Commands block() const;
  // The goalkeeper: on an arc in front of the goal in line with the ball; clears it when near.
  Commands goalie() const;

  // The kick (angle, power) that sends the ball `distance` m in `style`.
  KickChoice choose_kick(double distance, evaluator::KickStyle style) const;
  // Seconds we need from the action time to reach `point` (rolling model, from our predicted velocity).
  double time_to_reach(const Eigen::Vector2d& point) const;

 private:
  const WorldModel& world_;
  const KickModel& kicks_;
  KickApproach* approach_;
};

}  // namespace teamtune::agent
