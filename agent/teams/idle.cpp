#include "agent/teams/idle.h"

#include "agent/field.h"

namespace teamtune::agent {

Commands IdleAgent::think(const Percept& percept) {
  Commands commands;
  if (percept.game.play_mode == PlayMode::kBeforeKickOff) {
    commands.set_beam(kick_off_position(percept.game.unum, percept.game));
  }
  return commands;
}

}  // namespace teamtune::agent
