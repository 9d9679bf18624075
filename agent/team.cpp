#include "agent/team.h"

#include <stdexcept>

#include "agent/teams/chaser.h"
#include "agent/teams/idle.h"
#include "agent/teams/mrb.h"
#include "agent/teams/simple.h"

namespace teamtune::agent {

const std::vector<std::string>& builtin_team_names() {
  static const std::vector<std::string> kNames{"idle", "chaser", "simple", "mrb", "mrb-learned"};
  return kNames;
}

namespace {

// The learned-kick policy the built-in team of this name plays (mrb-learned's), or none.
std::shared_ptr<const KickPolicy> kick_policy_of_team(std::string_view name) {
  return name == "mrb-learned" ? builtin_kick_policy() : nullptr;
}

}  // namespace

TeamSpec parse_team_spec(std::string_view text) {
  for (const std::string& name : builtin_team_names()) {
    if (text == name) {
      TeamSpec spec{name, name == "mrb" || name == "mrb-learned", evaluator::Weights::defaults(),
                    kick_policy_of_team(name)};
      return spec;
    }
  }
  if (text.size() > 5 && text.substr(text.size() - 5) == ".json") {
    return TeamSpec{std::string(text), true, evaluator::Weights::from_file(std::string(text)), nullptr};
  }
  std::string choices;
  for (const std::string& name : builtin_team_names()) choices += (choices.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown team '" + std::string(text) + "' (expected one of: " + choices +
                              ", or a weights file ending in .json)");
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
