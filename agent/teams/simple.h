// The `simple` team, the rule-based reference that uses the complete agent: the player
// nearest the ball goes to it and kicks towards the goal; the others keep the kick-off
// formation shifted with the ball; the goalie plays the goalie skill.
#pragma once

#include "agent/player_agent.h"

namespace teamtune::agent {

class SimpleDecider final : public Decider {
 public:
  evaluator::IndividualAction decide(const WorldModel& world) override;
  std::unique_ptr<Decider> clone() const override { return std::make_unique<SimpleDecider>(*this); }
};

}  // namespace teamtune::agent
