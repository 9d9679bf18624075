// Action selection (Mainz Rolling Brains team description, RoboCup 2005, §2.4): classify
// the situation, generate the candidate team actions, predict each, rate it by
// equation (1)
//   u(a^T) = p(a^T, s^W) * sum_i w_{i, s^T} g_i(s^R(a^T, s^W))
// and choose the best (ties: the earlier in the catalogue). Then each player derives its
// own individual action from the team action by its uniform number.
#pragma once

#include <vector>

#include "evaluator/individual_action.h"
#include "evaluator/prediction.h"
#include "evaluator/situation.h"
#include "evaluator/team_action.h"
#include "evaluator/weights.h"
#include "evaluator/world_situation.h"

namespace teamtune::evaluator {

struct RatedAction {
  TeamAction action;
  double probability = 0;  // p; when not `rated`, possibly only an upper bound of it
  double utility = 0;      // u; when not `rated`, an upper bound of it (the first bound below)
  bool rated = true;       // false: one of its bounds could not beat the best so far
};

struct Decision {
  TacticalSituation situation = TacticalSituation::kLooseMidfield;
  BallAnalysis ball;
  TeamAction action;
  double utility = 0;
  std::vector<RatedAction> candidates;  // in catalogue order
};

// The weighted sum of goal functions of one (settled) resulting situation.
double weighted_goals(const ResultingSituation& result, const WorldSituation& world, const TeamAction& action,
                      const Weights& weights, TacticalSituation situation);

// Equation (1), or with expected utility the expectation over success and failure.
// Settles the outcomes it needs.
double utility(Prediction& prediction, const WorldSituation& world, const TeamAction& action,
               const Weights& weights, TacticalSituation situation);

// Chooses the candidate of highest utility, ties to the earlier in the catalogue. Since
// every g_i <= 1, a candidate whose p * sum_i w_i cannot beat the best utility found is
// not rated further, nor one whose tighter bound from goal_bound cannot (`every` rates
// them all, for inspection); the choice is the same. The weights must be >= 0, as every
// weights file and every point of the tuner are.
Decision decide(const WorldSituation& world, const Weights& weights, bool every = false);

// The part of `action` for the player with uniform number `unum`.
IndividualAction individual_action(const TeamAction& action, TacticalSituation situation, int unum,
                                   const WorldSituation& world);

}  // namespace teamtune::evaluator
