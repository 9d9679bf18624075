// Teams by name: the factory the simulator uses to create 11 agents for a side.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "agent/agent.h"
#include "agent/kick_policy.h"
#include "evaluator/weights.h"

namespace teamtune::agent {

// What the command line calls TEAM: a built-in team name (idle, chaser, simple, mrb,
// mrb-learned) or the path of a weights file, which plays the mrb agent with those weights.
// `mrb-learned` is `mrb` whose kick_to approaches the ball by the compiled-in learned
// kick policy (docs/LEARNING.md, "The learned kick in matches").
struct TeamSpec {
  std::string name;                 // the built-in name, or the weights file's path
  bool decision_layer = false;      // an mrb team
  evaluator::Weights weights;       // its weights (the defaults for `mrb`)
  std::shared_ptr<const KickPolicy> kick_policy;  // who drives kick_to's approach; none: the hand-coded one
};

// The built-in team names, in the order --help lists them.
const std::vector<std::string>& builtin_team_names();

// Parses a TEAM argument: a built-in name, or a path ending in .json (a weights file,
// read and checked now). Throws std::invalid_argument naming the value and the choices.
TeamSpec parse_team_spec(std::string_view text);

// One agent of the team; `unum` 1 is the goalie.
std::unique_ptr<Agent> make_agent(const TeamSpec& team, int unum);

}  // namespace teamtune::agent
