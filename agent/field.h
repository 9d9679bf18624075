// Field geometry in the team's own frame, from the game-state percept.
#pragma once

#include <Eigen/Core>

#include "agent/percept.h"

namespace teamtune::agent {

// The landmark's position in the own frame (z = 0, all flags lie on the ground).
Eigen::Vector2d flag_position(Flag flag, const pitch::FieldGeometry& field);

// Relative position (own frame, m) of a polar sighting.
Eigen::Vector3d to_cartesian(const Polar& polar);

// Centre of the opponent goal mouth on its goal line.
inline Eigen::Vector2d opponent_goal_centre(const GameState& game) {
  return {game.field.length / 2, 0};
}
inline Eigen::Vector2d own_goal_centre(const GameState& game) {
  return {-game.field.length / 2, 0};
}

}  // namespace teamtune::agent
