// The agent interface: the only way the simulator and a player talk (Percept in,
// Commands out). Each player is one object holding all of its own state.
#pragma once

#include <cstdint>
#include <memory>

#include "agent/commands.h"
#include "agent/percept.h"

namespace teamtune::agent {

// What an agent with a decision layer last decided, for the coordination metrics and
// the match record (agents without one report nothing).
struct DecisionReport {
  bool valid = false;
  double time = 0;                 // s, when it was decided
  double instant = 0;              // s, the team's decision instant it was taken for
  int situation = 0;               // evaluator::TacticalSituation
  std::int32_t team_action = -1;   // evaluator::TeamAction::code()
  std::int32_t previous_action = -1;  // the team action it held before (maintain)
  int action_kind = -1;            // evaluator::TeamActionKind of team_action (-1 for none)
  int skill = -1;                  // evaluator::IndividualKind of the player's own part (-1 for none)
};

// The names of what a DecisionReport holds as numbers, for the match statistics (the
// simulator tallies decisions by number and does not include the decision layer).
int situation_count();
const char* situation_label(int situation);  // "ours_attack", ...
int action_kind_count();
const char* action_kind_label(int kind);     // "pass", "dribble", ...

class Agent {
 public:
  virtual ~Agent() = default;
  // Called once per delivered percept (every 0.2 s per agent, staggered).
  virtual Commands think(const Percept& percept) = 0;
  virtual DecisionReport decision_report() const { return {}; }
  // An agent in the same state, which thinks from here on exactly as this one would: the
  // agent's part of a saved match (simcore/match.h, MatchSnapshot).
  virtual std::unique_ptr<Agent> clone() const = 0;
};

}  // namespace teamtune::agent
