// The complete agent (Mainz Rolling Brains team description, RoboCup 2005, §3): technical
// layer (percept in, commands out), world model, a decision layer, and the executor with
// its skills. All of a player's state lives in its PlayerAgent.
#pragma once

#include <memory>

#include "agent/agent.h"
#include "agent/world_model.h"
#include "evaluator/individual_action.h"

namespace teamtune::agent {

// The exchangeable decision layer: picks this cycle's individual action.
class Decider {
 public:
  virtual ~Decider() = default;
  virtual evaluator::IndividualAction decide(const WorldModel& world) = 0;
  virtual DecisionReport report() const { return {}; }
  virtual const evaluator::Weights* weights() const { return nullptr; }
};

class PlayerAgent final : public Agent {
 public:
  explicit PlayerAgent(std::unique_ptr<Decider> decider) : decider_(std::move(decider)) {}

  Commands think(const Percept& percept) override;
  DecisionReport decision_report() const override { return decider_->report(); }
  const evaluator::Weights* decision_weights() const override { return decider_->weights(); }

  const WorldModel& world_model() const { return world_; }
  const evaluator::IndividualAction& last_action() const { return action_; }
  const Decider& decider() const { return *decider_; }

 private:
  WorldModel world_;
  std::unique_ptr<Decider> decider_;
  evaluator::IndividualAction action_;
};

}  // namespace teamtune::agent
