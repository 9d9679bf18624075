// The small kinematic models the decision layer predicts with: how long a player needs
// to reach a point, and where a rolling ball will be.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "evaluator/physics_model.h"
#include "evaluator/world_situation.h"

namespace teamtune::evaluator {

// Seconds a player at `position` needs to come within `reach` of `point`: distance over
// the terminal speed plus the time constant of getting up to it. The player's current
// velocity is left out on purpose: teammates estimate each other's velocities from
// differences of sightings and disagree about them far more than about positions, and
// the team only acts together if its players rate the same world (docs/DECISION.md).
inline double reach_time(const Eigen::Vector2d& position, const Eigen::Vector2d& point, double reach,
                         const model::Rolling& rolling) {
  const double distance = (point - position).norm();
  if (distance <= reach) return 0.0;
  return (distance - reach) / rolling.terminal_speed() + rolling.tau;
}

// A rolling ball: position after t seconds.
inline Eigen::Vector2d ball_after(const Eigen::Vector2d& ball, const Eigen::Vector2d& velocity, double t) {
  return ball + velocity * (model::kBallRollingTau * (1.0 - std::exp(-t / model::kBallRollingTau)));
}

// Seconds a ball kicked to come to rest `rest` metres away needs to travel `s` metres
// (infinite if it stops short).
inline double ball_travel_time(double s, double rest) {
  if (s >= rest) return 1e9;
  return -model::kBallRollingTau * std::log(1.0 - s / rest);
}

// The logistic: a margin in seconds (positive: we are first) to a probability.
inline double logistic(double margin, double scale) { return 1.0 / (1.0 + std::exp(-margin / scale)); }

}  // namespace teamtune::evaluator
