// Percepts as the simulator sends them with exact vision, for tests of what the agent
// makes of them: exact geometry, so every expectation is known.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "agent/field.h"
#include "agent/percept.h"

namespace teamtune::agent {

inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

inline Polar polar_of(const Eigen::Vector3d& relative) {
  const double d = relative.norm();
  return {d, std::atan2(relative.y(), relative.x()) * kRadToDeg, 90.0 - std::acos(relative.z() / d) * kRadToDeg};
}

// A percept as the simulator would send it with exact vision, for a player standing at
// `self` (centre height 0.22) and the ball at `ball`.
inline Percept exact_percept(double taken_at, const Eigen::Vector2d& self, const Eigen::Vector3d& ball,
                             PlayMode mode = PlayMode::kPlayOn) {
  Percept p;
  p.game.play_mode = mode;
  p.game.unum = 5;
  p.game.time = taken_at + 0.1;
  p.vision.taken_at = taken_at;
  const Eigen::Vector3d eye(self.x(), self.y(), p.game.field.player_radius);
  for (int i = 0; i < kFlagCount; ++i) {
    const Eigen::Vector2d flag = flag_position(static_cast<Flag>(i), p.game.field);
    p.vision.flag_seen[i] = true;
    p.vision.flags[i] = polar_of(Eigen::Vector3d(flag.x(), flag.y(), 0) - eye);
  }
  p.vision.ball_seen = true;
  p.vision.ball = polar_of(ball - eye);
  p.vision.player_count = 1;
  p.vision.players[0] = {false, 7, polar_of(Eigen::Vector3d(10, 5, 0.22) - eye)};
  return p;
}

}  // namespace teamtune::agent
