#include "agent/teams/idle.h"

#include "agent/field.h"
#include "evaluator/formation.h"

namespace teamtune::agent {

Commands IdleAgent::think(const Percept& percept) {
  Commands commands;
  if (percept.game.play_mode == PlayMode::kBeforeKickOff) {
    commands.set_beam(evaluator::kick_off_position(percept.game.unum, percept.game.field));
  }
  return commands;
}

}  // namespace teamtune::agent
