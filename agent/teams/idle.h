// The `idle` team: beams to its kick-off formation and then stands still.
#pragma once

#include "agent/agent.h"

namespace teamtune::agent {

class IdleAgent final : public Agent {
 public:
  Commands think(const Percept& percept) override;
  std::unique_ptr<Agent> clone() const override { return std::make_unique<IdleAgent>(*this); }
};

}  // namespace teamtune::agent
