// The complete agent (Mainz Rolling Brains team description, RoboCup 2005, §3): technical
// layer (percept in, commands out), world model, a decision layer, and the executor with
// its skills. All of a player's state lives in its PlayerAgent.
#pragma once

#include <memory>

#include "agent/agent.h"
#include "agent/kick_approach.h"
#include "agent/world_model.h"
#include "evaluator/individual_action.h"

namespace teamtune::agent {

// The exchangeable decision layer: picks this cycle's individual action.
class Decider {
 public:
  virtual ~Decider() = default;
  virtual evaluator::IndividualAction decide(const WorldModel& world) = 0;
  virtual DecisionReport report() const { return {}; }
  // A decider in the same state (PlayerAgent::clone).
  virtual std::unique_ptr<Decider> clone() const = 0;
};

class PlayerAgent final : public Agent {
 public:
  // `kick_approach` (may be null): who drives kick_to's approach (agent/kick_approach.h).
  explicit PlayerAgent(std::unique_ptr<Decider> decider, std::unique_ptr<KickApproach> kick_approach = nullptr)
      : decider_(std::move(decider)), kick_approach_(std::move(kick_approach)) {}
  PlayerAgent(const PlayerAgent& other)
      : world_(other.world_),
        decider_(other.decider_->clone()),
        kick_approach_(other.kick_approach_ ? other.kick_approach_->clone() : nullptr),
        action_(other.action_) {}
  PlayerAgent& operator=(const PlayerAgent&) = delete;

  Commands think(const Percept& percept) override;
  // The decider's report with the skill this player plays (the individual action's kind).
  DecisionReport decision_report() const override;
  std::unique_ptr<Agent> clone() const override { return std::make_unique<PlayerAgent>(*this); }

  const WorldModel& world_model() const { return world_; }
  const evaluator::IndividualAction& last_action() const { return action_; }
  const Decider& decider() const { return *decider_; }

 private:
  WorldModel world_;
  std::unique_ptr<Decider> decider_;
  std::unique_ptr<KickApproach> kick_approach_;
  evaluator::IndividualAction action_;
};

}  // namespace teamtune::agent
