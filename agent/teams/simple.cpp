#include "agent/teams/simple.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "agent/field.h"
#include "agent/skills.h"
#include "evaluator/formation.h"

namespace teamtune::agent {
namespace {

using evaluator::IndividualAction;
using evaluator::KickStyle;

constexpr double kShotRange = 22.0;        // m from the goal within which we shoot
constexpr double kKickAhead = 20.0;        // m a forward kick travels otherwise
constexpr double kPostClearance = 0.8;     // m inside the post that shots aim at

bool our_restart(PlayMode mode) {
  return mode == PlayMode::kKickOffOurs || mode == PlayMode::kKickInOurs || mode == PlayMode::kCornerKickOurs ||
         mode == PlayMode::kGoalKickOurs;
}
bool their_restart(PlayMode mode) {
  return mode == PlayMode::kKickOffTheirs || mode == PlayMode::kKickInTheirs || mode == PlayMode::kCornerKickTheirs ||
         mode == PlayMode::kGoalKickTheirs;
}

}  // namespace

IndividualAction SimpleDecider::decide(const WorldModel& world) {
  const GameState& game = world.game();
  if (game.unum == 1) return IndividualAction::goalie();
  const double t = world.action_time();
  const Eigen::Vector2d ball = world.ball_position_at(t).head<2>();
  if (their_restart(game.play_mode)) return IndividualAction::move_to(evaluator::shifted_formation(game.unum, ball, game.field));

  // the field player who reaches the ball first (as far as we can tell) takes it
  const Skills skills(world);
  const double my_time = skills.time_to_reach(ball);
  const double speed = world.rolling().terminal_speed();
  bool mine = true;
  for (int unum = 2; unum <= game.players_per_team && mine; ++unum) {
    if (unum == game.unum) continue;
    const PlayerEstimate& mate = world.teammate(unum);
    if (!mate.known) continue;
    const double their_time = (mate.position_at(t, 0.5) - ball).norm() / speed;
    mine = my_time < their_time || (my_time == their_time && game.unum < unum);
  }
  if (!mine && !our_restart(game.play_mode)) return IndividualAction::move_to(evaluator::shifted_formation(game.unum, ball, game.field));
  if (!mine) return IndividualAction::move_to(evaluator::shifted_formation(game.unum, ball, game.field));

  // shoot at the side of the goal away from their goalie; from afar, kick forwards
  const Eigen::Vector2d goal = opponent_goal_centre(game);
  Eigen::Vector2d aim = goal;
  const PlayerEstimate& keeper = world.opponent(1);
  if (keeper.known) aim.y() += (keeper.position.y() > 0 ? -1.0 : 1.0) * (game.field.goal_width / 2 - kPostClearance);
  if ((aim - ball).norm() < kShotRange) return IndividualAction::kick(aim, KickStyle::kShot);
  const Eigen::Vector2d forward = ball + (aim - ball).normalized() * kKickAhead;
  return IndividualAction::kick(forward, KickStyle::kPass);
}

}  // namespace teamtune::agent
