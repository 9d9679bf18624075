#include "agent/team.h"

#include <stdexcept>

#include "agent/builtin/chaser.h"
#include "agent/builtin/idle.h"
#include "agent/simple_team.h"

namespace teamtune::agent {

const std::vector<std::string>& builtin_team_names() {
  static const std::vector<std::string> kNames{"idle", "chaser", "simple"};
  return kNames;
}

TeamSpec parse_team_spec(std::string_view text) {
  for (const std::string& name : builtin_team_names()) {
    if (text == name) return TeamSpec{name};
  }
  std::string choices;
  for (const std::string& name : builtin_team_names()) choices += (choices.empty() ? "" : ", ") + name;
  throw std::invalid_argument("unknown team '" + std::string(text) + "' (expected one of: " + choices + ")");
}

std::unique_ptr<Agent> make_agent(const TeamSpec& team, int /*unum*/) {
  if (team.name == "idle") return std::make_unique<IdleAgent>();
  if (team.name == "chaser") return std::make_unique<ChaserAgent>();
  if (team.name == "simple") return std::make_unique<PlayerAgent>(std::make_unique<SimpleDecider>());
  throw std::invalid_argument("unknown team '" + team.name + "'");
}

}  // namespace teamtune::agent
