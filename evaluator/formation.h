// Positions for players not directly involved in a team action: a 4-4-2 scaled to the
// field, shifted with the ball and, per tactical situation, pushed up or dropped back.
#pragma once

#include <Eigen/Core>

#include "evaluator/situation.h"
#include "evaluator/world_situation.h"

namespace teamtune::evaluator {

// The kick-off position of `unum` (own half; 1 is the goalie on its line).
Eigen::Vector2d kick_off_position(int unum, const pitch::FieldGeometry& field);

// The kick-off position moved part of the way with the ball (the `simple` team's spots).
Eigen::Vector2d shifted_formation(int unum, const Eigen::Vector2d& ball, const pitch::FieldGeometry& field);

// The same, pushed up or dropped back for `situation`: the position of `unum` when the
// ball is at `ball` in `situation`.
Eigen::Vector2d formation_position(int unum, const Eigen::Vector2d& ball, TacticalSituation situation,
                                   const pitch::FieldGeometry& field);

}  // namespace teamtune::evaluator
