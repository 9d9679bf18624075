#include "agent/situation_input.h"

namespace teamtune::agent {

evaluator::Restart restart_of(PlayMode mode) {
  switch (mode) {
    case PlayMode::kKickOffOurs:
    case PlayMode::kKickInOurs:
    case PlayMode::kCornerKickOurs:
    case PlayMode::kGoalKickOurs: return evaluator::Restart::kOurs;
    case PlayMode::kKickOffTheirs:
    case PlayMode::kKickInTheirs:
    case PlayMode::kCornerKickTheirs:
    case PlayMode::kGoalKickTheirs: return evaluator::Restart::kTheirs;
    default: return evaluator::Restart::kNone;
  }
}

evaluator::WorldSituation situation_from_game(const GameState& game, std::int32_t previous_action, double t) {
  evaluator::WorldSituation s;
  s.time = t;
  s.field = game.field;
  s.restart = restart_of(game.play_mode);
  s.kick_off = game.play_mode == PlayMode::kKickOffOurs || game.play_mode == PlayMode::kKickOffTheirs;
  s.players_per_team = game.players_per_team;
  s.self = game.unum;
  s.previous_action = previous_action;
  return s;
}

}  // namespace teamtune::agent
