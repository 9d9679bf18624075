// The parts of the world situation s^W that the game state gives: the pitch, the restart
// and who decides. The mrb agent adds what its world model estimates; the oracle of the
// coordination metric (measure/oracle.h) adds the simulator's truth. One conversion for
// both, so that the two can differ only in what they see.
#pragma once

#include <cstdint>

#include "agent/percept.h"
#include "evaluator/world_situation.h"

namespace teamtune::agent {

// Whose restart the play mode is, as the decision layer classifies it.
evaluator::Restart restart_of(PlayMode mode);

// s^W without the ball and the players, for a decision at time t (s) taken by the
// player of `game`, which held `previous_action` (a TeamAction code, -1: none).
evaluator::WorldSituation situation_from_game(const GameState& game, std::int32_t previous_action, double t);

}  // namespace teamtune::agent
