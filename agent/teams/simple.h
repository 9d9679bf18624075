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

// The formation spot of `unum` when the ball is at `ball` (own frame): the kick-off
// position moved part of the way with the ball, used by `simple` and by team actions.
Eigen::Vector2d shifted_formation(int unum, const Eigen::Vector2d& ball, const GameState& game);

}  // namespace teamtune::agent
