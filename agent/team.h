// Teams by name: the factory the simulator uses to create 11 agents for a side.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "agent/agent.h"
#include "evaluator/weights.h"

namespace teamtune::agent {

// What the command line calls TEAM: a built-in team name (idle, chaser, simple, mrb)
// or the path of a weights file, which plays the mrb agent with those weights.
struct TeamSpec {
  std::string name;                 // the built-in name, or the weights file's path
  bool decision_layer = false;      // an mrb team
  evaluator::Weights weights;       // its weights (the defaults for `mrb`)
};

// The built-in team names, in the order --help lists them.
const std::vector<std::string>& builtin_team_names();

// Parses a TEAM argument: a built-in name, or a path ending in .json (a weights file,
// read and checked now). Throws std::invalid_argument naming the value and the choices.
TeamSpec parse_team_spec(std::string_view text);

// One agent of the team; `unum` 1 is the goalie.
std::unique_ptr<Agent> make_agent(const TeamSpec& team, int unum);

}  // namespace teamtune::agent
