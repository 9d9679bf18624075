// The field of one match: the config's geometry with the per-seed draws resolved.
#pragma once

#include <Eigen/Core>

#include "pitch/field_geometry.h"
#include "simcore/match_config.h"
#include "simcore/streams.h"

namespace teamtune::simcore {

enum class Side : int { kLeft = 0, kRight = 1 };
inline constexpr Side other(Side side) { return side == Side::kLeft ? Side::kRight : Side::kLeft; }
inline constexpr int index_of(Side side) { return static_cast<int>(side); }
// +1 for the left team (whose frame is the world frame), -1 for the right team
inline constexpr double frame_sign(Side side) { return side == Side::kLeft ? 1.0 : -1.0; }
inline constexpr const char* side_name(Side side) { return side == Side::kLeft ? "left" : "right"; }

struct Field {
  double length = 105;   // m
  double width = 68;     // m
  double ball_mass = 0.43;  // kg

  double half_length() const { return length / 2; }
  double half_width() const { return width / 2; }

  // Resolves the random field size and ball mass (if enabled) from the match seed.
  static Field draw(const MatchConfig& config, Random& random);
};

// The pitch of a match as the agents are told it: the config's sizes, the drawn field.
pitch::FieldGeometry field_geometry(const MatchConfig& config, const Field& field);

// A world-frame point or vector seen in a team's own frame (x and y negated for the right team).
inline Eigen::Vector3d to_team_frame(const Eigen::Vector3d& world, Side side) {
  const double s = frame_sign(side);
  return {s * world.x(), s * world.y(), world.z()};
}
inline Eigen::Vector2d to_team_frame(const Eigen::Vector2d& world, Side side) { return frame_sign(side) * world; }
inline Eigen::Vector3d to_world_frame(const Eigen::Vector3d& team, Side side) { return to_team_frame(team, side); }
inline Eigen::Vector2d to_world_frame(const Eigen::Vector2d& team, Side side) { return to_team_frame(team, side); }

}  // namespace teamtune::simcore
