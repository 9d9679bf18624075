#include "agent/field.h"

#include <array>
#include <cmath>
#include <numbers>

namespace teamtune::agent {

Eigen::Vector2d flag_position(Flag flag, const base::FieldGeometry& field) {
  const double x = field.length / 2;
  const double y = field.width / 2;
  const double post = field.goal_width / 2;
  switch (flag) {
    case Flag::kOwnCornerRight: return {-x, -y};
    case Flag::kOwnCornerLeft: return {-x, y};
    case Flag::kOppCornerRight: return {x, -y};
    case Flag::kOppCornerLeft: return {x, y};
    case Flag::kOwnGoalPostRight: return {-x, -post};
    case Flag::kOwnGoalPostLeft: return {-x, post};
    case Flag::kOppGoalPostRight: return {x, -post};
    case Flag::kOppGoalPostLeft: return {x, post};
  }
  return {0, 0};
}

Eigen::Vector3d to_cartesian(const Polar& polar) {
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  const double theta = polar.theta * kDegToRad;
  const double phi = polar.phi * kDegToRad;
  const double horizontal = polar.distance * std::cos(phi);
  return {horizontal * std::cos(theta), horizontal * std::sin(theta), polar.distance * std::sin(phi)};
}

Eigen::Vector2d kick_off_position(int unum, const GameState& game) {
  // fractions of the half-length (x, towards the own goal) and half-width (y)
  static constexpr std::array<std::array<double, 2>, kMaxPlayersPerTeam> kFormation{{
      {-0.98, 0.00},                                // 1 goalie, just in front of the line
      {-0.62, -0.45}, {-0.66, -0.15}, {-0.66, 0.15}, {-0.62, 0.45},  // defenders
      {-0.33, -0.50}, {-0.36, -0.17}, {-0.36, 0.17}, {-0.33, 0.50},  // midfield
      {-0.03, -0.06}, {-0.10, 0.12},                // forwards near the centre spot
  }};
  const int index = (unum >= 1 && unum <= kMaxPlayersPerTeam) ? unum - 1 : kMaxPlayersPerTeam - 1;
  const double half_length = game.field.length / 2;
  const double half_width = game.field.width / 2;
  double x = kFormation[index][0] * half_length;
  if (index == 0) x = -half_length + 0.5;
  return {x, kFormation[index][1] * half_width};
}

}  // namespace teamtune::agent
