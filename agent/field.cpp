#include "agent/field.h"

#include <array>
#include <cmath>
#include <numbers>

namespace teamtune::agent {

Eigen::Vector2d flag_position(Flag flag, const pitch::FieldGeometry& field) {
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

}  // namespace teamtune::agent
