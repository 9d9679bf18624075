#include "simcore/field.h"

#include <cmath>

namespace teamtune::simcore {

Field Field::draw(const MatchConfig& config, Random& random) {
  Field field;
  field.length = config.field.length;
  field.width = config.field.width;
  field.ball_mass = config.ball.mass;
  // the 2005 server: FieldLength = floor(uniform(100.0, 110.9)), FieldWidth = floor(uniform(64.0, 75.9))
  if (config.field.random_size) {
    field.length = std::floor(random.uniform(100.0, 110.9));
    field.width = std::floor(random.uniform(64.0, 75.9));
  }
  if (config.ball.random_mass) field.ball_mass = random.uniform(kLightestRandomBall, kHeaviestRandomBall);
  return field;
}

pitch::FieldGeometry field_geometry(const MatchConfig& config, const Field& field) {
  pitch::FieldGeometry geometry;
  geometry.length = field.length;
  geometry.width = field.width;
  geometry.goal_width = config.field.goal_width;
  geometry.penalty_area_depth = config.field.penalty_area_depth;
  geometry.penalty_area_width = config.field.penalty_area_width;
  geometry.free_kick_distance = config.referee.free_kick_distance;
  geometry.player_radius = config.player.radius;
  geometry.ball_radius = config.ball.radius;
  return geometry;
}

}  // namespace teamtune::simcore
