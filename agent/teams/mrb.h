// The `mrb` team: the complete agent with the decision layer of the Mainz Rolling Brains
// team description, RoboCup 2005, §2 — every player classifies the situation, rates the
// candidate team actions by equation (1) with its weights and plays its own part of the
// best one. No communication: the players agree because they run the same procedure on
// similar world models.
#pragma once

#include "agent/player_agent.h"
#include "agent/world_model.h"
#include "evaluator/evaluator.h"
#include "evaluator/weights.h"

namespace teamtune::agent {

// Decisions are taken for instants on the match clock every kDecisionPeriod, which every
// player knows without being told: each player decides, on its own percept, for the first
// instant at or after its commands take effect. Players whose percepts are staggered then
// still rate the same moment, so they differ only by what they have seen, not by when.
inline constexpr double kDecisionPeriod = 0.2;  // s, the vision interval
double decision_instant(double action_time);

// The world situation s^W as this agent sees it, predicted to time t.
evaluator::WorldSituation world_situation(const WorldModel& world, std::int32_t previous_action, double t);

class MrbDecider final : public Decider {
 public:
  explicit MrbDecider(const evaluator::Weights& weights) : weights_(weights) {}

  evaluator::IndividualAction decide(const WorldModel& world) override;
  DecisionReport report() const override { return report_; }
  std::unique_ptr<Decider> clone() const override { return std::make_unique<MrbDecider>(*this); }
  const evaluator::Decision& last_decision() const { return decision_; }
  const evaluator::Weights& weights() const { return weights_; }

 private:
  evaluator::Weights weights_;
  evaluator::Decision decision_;
  DecisionReport report_;
};

}  // namespace teamtune::agent
