#include "agent/team.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "base/json_fields.h"

#include "agent/teams/chaser.h"
#include "agent/teams/idle.h"
#include "agent/teams/mrb.h"
#include "agent/teams/simple.h"

namespace teamtune::agent {

const std::vector<BuiltinTeam>& builtin_teams() {
  static const std::vector<BuiltinTeam> kTeams{{"idle", false, false},
                                               {"chaser", false, false},
                                               {"simple", false, false},
                                               {"mrb", true, false},
                                               {"mrb-learned", true, true}};
  return kTeams;
}

const std::vector<std::string>& builtin_team_names() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const BuiltinTeam& team : builtin_teams()) names.emplace_back(team.name);
    return names;
  }();
  return kNames;
}

std::optional<BuiltinTeam> builtin_team(std::string_view name) {
  for (const BuiltinTeam& team : builtin_teams()) {
    if (name == team.name) return team;
  }
  return std::nullopt;
}

TeamSpec parse_team_spec(std::string_view text) {
  if (const std::optional<BuiltinTeam> builtin = builtin_team(text)) {
    return TeamSpec{builtin->name, builtin->decision_layer, evaluator::Weights::defaults(),
                    builtin->learned_kick ? builtin_kick_policy() : nullptr};
  }
  if (text.size() > 5 && text.substr(text.size() - 5) == ".json") {
    return TeamSpec{std::string(text), true, evaluator::Weights::from_file(std::string(text)), nullptr};
  }
  std::string choices;
  for (const std::string& name : builtin_team_names()) choices += (choices.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown team '" + std::string(text) + "' (expected one of: " + choices +
                              ", or a weights file ending in .json)");
}

namespace {

template <class Fields, class Team>
void bind_team(Fields& f, Team& team) {
  f.field("name", team.name, base::kRequired);
  // the learned kick (the compiled-in policy) when it plays; absent: the hand-coded kick_to
  if constexpr (Fields::kReading) {
    if (f.has("kick")) {
      std::string kick;
      f.field("kick", kick);
      if (kick != "learned") f.fail("kick", "'" + kick + "' is not a kick (expected learned)");
      team.kick_policy = builtin_kick_policy();
    }
  } else if (team.kick_policy) {
    // a run is reproduced from its config alone: a policy read from a file is not stored
    if (team.kick_policy != builtin_kick_policy()) {
      throw std::invalid_argument("team '" + team.name + "': only the compiled-in learned kick (mrb-learned's) can be stored");
    }
    f.put("kick", "learned");
  }
  if constexpr (Fields::kReading) {
    team.decision_layer = f.has("weights");
    if (team.decision_layer) {
      f.section("weights", [&] { evaluator::bind_fields(f, team.weights); });
    } else {
      f.raw("weights");
      if (team.kick_policy) f.fail("kick", "a team without weights has no learned kick (the mrb agent's)");
      const std::optional<BuiltinTeam> builtin = builtin_team(team.name);
      if (!builtin || builtin->decision_layer) f.fail("name", "'" + team.name + "' is not a built-in team without weights");
      team.weights = evaluator::Weights::defaults();
    }
  } else if (team.decision_layer) {
    f.section("weights", [&] { evaluator::bind_fields(f, team.weights); });
  }
}

}  // namespace

void bind_fields(base::JsonReader& fields, TeamSpec& team) { bind_team(fields, team); }
void bind_fields(base::JsonWriter& fields, const TeamSpec& team) { bind_team(fields, team); }

nlohmann::json team_to_json(const TeamSpec& team) {
  base::JsonWriter writer;
  bind_team(writer, team);
  return std::move(writer).document();
}

TeamSpec team_from_json(const nlohmann::json& document, const std::string& source) {
  TeamSpec team;
  base::JsonReader reader(document, source);
  bind_team(reader, team);
  reader.finish();
  return team;
}

std::unique_ptr<Agent> make_agent(const TeamSpec& team, int /*unum*/) {
  if (team.decision_layer) {
    return std::make_unique<PlayerAgent>(
        std::make_unique<MrbDecider>(team.weights),
        team.kick_policy ? std::make_unique<PolicyKickApproach>(team.kick_policy) : nullptr);
  }
  if (team.name == "idle") return std::make_unique<IdleAgent>();
  if (team.name == "chaser") return std::make_unique<ChaserAgent>();
  if (team.name == "simple") return std::make_unique<PlayerAgent>(std::make_unique<SimpleDecider>());
  throw std::invalid_argument("unknown team '" + team.name + "'");
}

}  // namespace teamtune::agent
