// Teams by name: the factory the simulator uses to create 11 agents for a side.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agent/agent.h"
#include "agent/kick_policy.h"
#include "evaluator/weights.h"

namespace teamtune::base {
class JsonReader;
class JsonWriter;
}  // namespace teamtune::base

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

// The built-in teams, in the order --help lists them: the one catalogue of their names
// and of what each plays.
struct BuiltinTeam {
  const char* name;
  bool decision_layer;  // an mrb agent with the default weights
  bool learned_kick;    // its kick_to approaches by the compiled-in kick policy
};
const std::vector<BuiltinTeam>& builtin_teams();
const std::vector<std::string>& builtin_team_names();
// The catalogue entry of this name, if any.
std::optional<BuiltinTeam> builtin_team(std::string_view name);

// Parses a TEAM argument: a built-in name, or a path ending in .json (a weights file,
// read and checked now). Throws std::invalid_argument naming the value and the choices.
TeamSpec parse_team_spec(std::string_view text);

// A team as a run config and the worker protocol store it: {"name": ...} for a built-in
// team without a decision layer; {"name": ..., "weights": {...}} (the weights in full, so
// the run depends on no file and no compiled default) and "kick": "learned" when it plays
// the compiled-in kick policy, for a decision-layer team.
// @throws std::invalid_argument for a team whose kick policy is not the compiled-in one.
nlohmann::json team_to_json(const TeamSpec& team);
// The same, as a section of a larger file (a run config's opponents).
void bind_fields(base::JsonReader& fields, TeamSpec& team);
void bind_fields(base::JsonWriter& fields, const TeamSpec& team);
// @throws std::invalid_argument naming `source` and the key.
TeamSpec team_from_json(const nlohmann::json& document, const std::string& source);

// One agent of the team; `unum` 1 is the goalie.
std::unique_ptr<Agent> make_agent(const TeamSpec& team, int unum);

}  // namespace teamtune::agent
