// The pitch as the players know it: the sizes every layer reasons with. The simulator's
// match config sets them, each percept carries them to the agents, and the decision
// layer's world situation holds them (docs/SIMULATOR.md has the figures' sources).
// The defaults here are the only place these figures are written down.
#pragma once

#include <Eigen/Core>

namespace teamtune::pitch {

struct FieldGeometry {
  double length = 105;                // m, goal line to goal line
  double width = 68;                  // m, side line to side line
  double goal_width = 7.32;           // m, between the posts
  double penalty_area_depth = 16.5;   // m from the goal line
  double penalty_area_width = 40.32;  // m, 2 * 16.5 + goal width
  double free_kick_distance = 9.15;   // m, opponents are cleared from this radius at restarts
  double player_radius = 0.22;        // m
  double ball_radius = 0.111;         // m

  double half_length() const { return length / 2; }
  double half_width() const { return width / 2; }
  // in a team's own frame, which attacks +x
  Eigen::Vector2d opponent_goal() const { return {length / 2, 0}; }
  Eigen::Vector2d own_goal() const { return {-length / 2, 0}; }
  bool operator==(const FieldGeometry& other) const = default;
};

// The standard pitch: the 2004-2005 RoboCup 3D league's, which the match config defaults to.
inline constexpr FieldGeometry kStandardField{};

}  // namespace teamtune::pitch
