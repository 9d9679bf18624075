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
//
// reach_time is reach_time_beyond(reach_distance(...)); the two halves are apart so that
// a caller can test the cheap reach_time_floor first and skip the exp.
inline double reach_distance(const Eigen::Vector2d& position, const Eigen::Vector2d& point, double reach) {
  return std::max(0.0, (point - position).norm() - reach);
}

inline double reach_time_beyond(double beyond, const model::Rolling& rolling) {
  const double v = rolling.terminal_speed();
  return beyond / v + rolling.tau * (1.0 - std::exp(-beyond / (v * rolling.tau)));
}

inline double reach_time(const Eigen::Vector2d& position, const Eigen::Vector2d& point, double reach,
                         const model::Rolling& rolling) {
  return reach_time_beyond(reach_distance(position, point, reach), rolling);
}

// A lower bound of reach_time_beyond(beyond) that is exact in floating point, not only in
// the reals: reach_time_beyond rounds beyond / v (this very value) plus a term that is
// >= 0 (tau > 0 and exp(-x) <= 1 for x >= 0), and rounding is monotone. So a test
// against it gives the same answer as against reach_time, without the exp.
inline double reach_time_floor(double beyond, const model::Rolling& rolling) {
  return beyond / rolling.terminal_speed();
}

// A rolling ball: how far along its velocity it has come after t seconds, in seconds of
// that velocity.
inline double ball_rolled(double t) { return model::kBallRollingTau * (1.0 - std::exp(-t / model::kBallRollingTau)); }

// A rolling ball: position after t seconds.
inline Eigen::Vector2d ball_after(const Eigen::Vector2d& ball, const Eigen::Vector2d& velocity, double t) {
  return ball + velocity * ball_rolled(t);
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
