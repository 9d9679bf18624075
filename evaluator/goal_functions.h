// Goal functions g_i(s^R) in [0, 1] (Mainz Rolling Brains team description, RoboCup 2005,
// §2.3): how far a resulting situation realises one goal. Each is named; docs/DECISION.md
// gives its formula and meaning.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string_view>

#include "evaluator/prediction.h"
#include "evaluator/team_action.h"
#include "evaluator/world_situation.h"

namespace teamtune::evaluator {

enum class GoalId : std::uint8_t {
  kBallNearOpponentGoal,
  kBallFarFromOwnGoal,
  kPossession,
  kFreePassPartners,
  kShotChance,
  kOpponentsCovered,
  kPlayersInAttackingArea,
  kDefensiveShape,
  kSpaceAroundBallHolder,
  kMaintain,
};
inline constexpr int kGoalCount = 10;

const char* goal_name(GoalId goal);
std::optional<GoalId> goal_from_name(std::string_view name);

// g_goal(s^R); `world` gives the field and the previous team action (for maintain).
// The result must be settled (prediction.h) for the goals that look at players.
double goal_value(GoalId goal, const ResultingSituation& result, const WorldSituation& world, const TeamAction& action);

// Whether a goal depends on where the players end up (then it needs a settled result).
bool needs_players(GoalId goal);

// goal_value of a goal that does not need the players (!needs_players), 0 for the others;
// inline (below), since decide() rates every candidate's outcomes by these before it
// settles any.
inline double ball_goal_value(GoalId goal, const BallOutcome& result, const WorldSituation& world,
                              const TeamAction& action);

// An upper bound of goal_value(goal, result, ...) from the result's ball and control
// alone, so before settling: exact for the goals that do not need the players, and for
// the others 0 where the ball or control rules them out, the shot chance's distance
// factor, else 1.
double goal_bound(GoalId goal, const BallOutcome& result, const WorldSituation& world, const TeamAction& action);

// The distances and counts the goal functions use, named so docs and tests can cite them.
namespace goal_parameters {
inline constexpr double kFreeRadius = 3.0;        // m: no opponent this close to a free partner
inline constexpr double kLaneWidth = 1.5;         // m: ... nor this close to the pass lane
inline constexpr double kFreePartnersFull = 4.0;  // free partners that count as 1
inline constexpr double kShotRange = 25.0;        // m: beyond it no shot chance
inline constexpr double kBlockRadius = 0.5;       // m an opponent covers of the goal mouth
inline constexpr double kCoverRadius = 3.0;       // m: an opponent with one of ours this close is covered
inline constexpr double kAttackersFull = 4.0;     // field players in the attacking third that count as 1
inline constexpr double kSpaceFull = 10.0;        // m to the nearest opponent that count as 1
// Safety saturates: a third of the field length from the own goal centre (about where
// the defensive third ends) the ball is safe, and further upfield is no safer.
// Unsaturated, this goal rewarded every metre upfield as ball_near_opponent_goal does.
inline constexpr double kSafeFraction = 1.0 / 3.0;
// Cover saturates too: a back four behind the ball is full cover. As a share of the whole
// team, defensive_shape rose with every player the ball passed, up to the opponent goal.
inline constexpr double kCoverFull = 4.0;  // field players behind the ball that count as 1
}  // namespace goal_parameters

// |p - (goal_x, 0)|, the same bits as (p - goal).norm(), but without building the goal
// vector: GCC stores its two halves apart and loads them back as one, which stalls store
// forwarding; in ball_goal_value, rated for every candidate's outcomes, that was a third
// of the time of decide() itself.
inline double distance_to_goal(const Eigen::Vector2d& p, double goal_x) {
  const double dx = p.x() - goal_x;
  const double dy = p.y();
  return std::sqrt(dx * dx + dy * dy);
}

inline double ball_goal_value(GoalId goal, const BallOutcome& r, const WorldSituation& world,
                              const TeamAction& action) {
  const pitch::FieldGeometry& field = world.field;
  const auto clamp01 = [](double x) { return std::clamp(x, 0.0, 1.0); };
  switch (goal) {
    case GoalId::kBallNearOpponentGoal:
      return r.control == Control::kGoal ? 1.0
                                         : clamp01(1.0 - distance_to_goal(r.ball, field.half_length()) / field.length);
    case GoalId::kBallFarFromOwnGoal:
      return clamp01(distance_to_goal(r.ball, -field.half_length()) / (goal_parameters::kSafeFraction * field.length));
    case GoalId::kPossession:
      return r.control == Control::kOurs || r.control == Control::kGoal ? 1.0 : (r.control == Control::kLoose ? 0.5 : 0.0);
    case GoalId::kMaintain: return action.code() == world.previous_action ? 1.0 : 0.0;
    default: return 0.0;  // a goal that needs the players
  }
}

}  // namespace teamtune::evaluator
