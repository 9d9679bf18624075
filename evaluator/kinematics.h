// The small kinematic models the decision layer predicts with: how long a player needs
// to reach a point, and where a rolling ball will be.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "evaluator/physics_model.h"
#include "evaluator/world_situation.h"

namespace teamtune::evaluator {

// Seconds a player at `position` needs to come within `reach` of `point`, starting from
// rest: d / v + tau (1 - exp(-d / (v tau))) for the distance d beyond reach, which grows
// like the drive model's distance and tends to d / v + tau (the time constant of getting
// up to terminal speed v). It is continuous in d, so that centimetres between teammates'
// estimates give milliseconds, not a whole tau. The player's current velocity is left out
// on purpose: teammates estimate each other's velocities from differences of sightings
// and disagree about them far more than about positions, and the team only acts together
// if its players rate the same world (docs/DECISION.md).
inline double reach_time(const Eigen::Vector2d& position, const Eigen::Vector2d& point, double reach,
                         const model::Rolling& rolling) {
  const double beyond = std::max(0.0, (point - position).norm() - reach);
  const double v = rolling.terminal_speed();
  return beyond / v + rolling.tau * (1.0 - std::exp(-beyond / (v * rolling.tau)));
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
