// The agent interface: the only way the simulator and a player talk (Percept in,
// Commands out). Each player is one object holding all of its own state.
#pragma once

#include "agent/commands.h"
#include "agent/percept.h"

namespace teamtune::agent {

class Agent {
 public:
  virtual ~Agent() = default;
  // Called once per delivered percept (every 0.2 s per agent, staggered).
  virtual Commands think(const Percept& percept) = 0;
};

}  // namespace teamtune::agent
