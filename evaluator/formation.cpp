#include "evaluator/formation.h"

#include <algorithm>
#include <array>

namespace teamtune::evaluator {
namespace {

// fractions of the half-length and half-width
constexpr std::array<std::array<double, 2>, kMaxPlayers> kKickOff{{
    {-0.98, 0.00},                                                // 1 goalie
    {-0.62, -0.45}, {-0.66, -0.15}, {-0.66, 0.15}, {-0.62, 0.45},  // defenders
    {-0.33, -0.50}, {-0.36, -0.17}, {-0.36, 0.17}, {-0.33, 0.50},  // midfield
    {-0.03, -0.06}, {-0.10, 0.12},                                 // forwards
}};

constexpr double kFollowX = 0.6;  // share of the ball's x the block follows
constexpr double kFollowY = 0.35; // and of its y

// per situation: how far (m) the whole block moves up (+) or back (-)
double push(TacticalSituation situation) {
  switch (situation) {
    case TacticalSituation::kOursAttack: return 14.0;
    case TacticalSituation::kOursMidfield: return 12.0;
    case TacticalSituation::kOursDefence: return 10.0;
    case TacticalSituation::kOwnRestart: return 4.0;
    case TacticalSituation::kLooseAttack:
    case TacticalSituation::kLooseMidfield:
    case TacticalSituation::kLooseDefence: return 0.0;
    case TacticalSituation::kTheirsAttack: return -2.0;
    case TacticalSituation::kTheirsMidfield: return -4.0;
    case TacticalSituation::kTheirsDefence: return -6.0;
    case TacticalSituation::kTheirRestart: return -4.0;
  }
  return 0.0;
}

}  // namespace

Eigen::Vector2d kick_off_position(int unum, const pitch::FieldGeometry& field) {
  const int index = std::clamp(unum, 1, kMaxPlayers) - 1;
  if (index == 0) return {-field.half_length() + 0.5, 0};
  return {kKickOff[index][0] * field.half_length(), kKickOff[index][1] * field.half_width()};
}

namespace {

// the kick-off position moved part of the way with the ball, before any push
Eigen::Vector2d followed(int unum, const Eigen::Vector2d& ball, const pitch::FieldGeometry& field) {
  const Eigen::Vector2d base = kick_off_position(unum, field);
  return {base.x() + kFollowX * (ball.x() + 0.3 * field.half_length()), base.y() + kFollowY * ball.y()};
}

// built whole, not clamped in place: the callers load the two halves as one, which two
// separate stores would make wait (store forwarding)
Eigen::Vector2d on_the_field(double x, double y, const pitch::FieldGeometry& field) {
  return {std::clamp(x, -field.half_length() + 3.0, field.half_length() - 3.0),
          std::clamp(y, -field.half_width() + 1.0, field.half_width() - 1.0)};
}

}  // namespace

Eigen::Vector2d shifted_formation(int unum, const Eigen::Vector2d& ball, const pitch::FieldGeometry& field) {
  const Eigen::Vector2d spot = followed(unum, ball, field);
  return on_the_field(spot.x(), spot.y(), field);
}

Eigen::Vector2d formation_position(int unum, const Eigen::Vector2d& ball, TacticalSituation situation,
                                   const pitch::FieldGeometry& field) {
  const Eigen::Vector2d spot = followed(unum, ball, field);
  return on_the_field(spot.x() + push(situation), spot.y(), field);
}

}  // namespace teamtune::evaluator
