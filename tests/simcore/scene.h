// Building blocks for simulator tests: scripted agents and small constructed scenes.
#pragma once

#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "agent/agent.h"
#include "agent/teams/idle.h"
#include "simcore/match.h"

namespace teamtune::simcore::testing {

// An agent whose think() is a lambda (a real agent, driven by the test).
class ScriptedAgent final : public agent::Agent {
 public:
  std::unique_ptr<agent::Agent> clone() const override { return std::make_unique<ScriptedAgent>(*this); }
  using Script = std::function<agent::Commands(const agent::Percept&)>;
  explicit ScriptedAgent(Script script) : script_(std::move(script)) {}
  agent::Commands think(const agent::Percept& percept) override { return script_(percept); }

 private:
  Script script_;
};

// Agents that never act (not even beam), so a test places every player itself.
inline Match::AgentList passive_team(int players) {
  Match::AgentList team;
  for (int i = 0; i < players; ++i) {
    team.push_back(std::make_unique<ScriptedAgent>([](const agent::Percept&) { return agent::Commands{}; }));
  }
  return team;
}

// A match of passive agents; `left_first` (unum 1 of the left team) may be replaced.
inline std::unique_ptr<Match> passive_match(const MatchConfig& config, std::uint64_t seed,
                                            std::unique_ptr<agent::Agent> left_first = nullptr) {
  Match::AgentList left = passive_team(config.player.per_team);
  if (left_first) left[0] = std::move(left_first);
  return std::make_unique<Match>(config, seed, std::move(left), passive_team(config.player.per_team), "test", "test");
}

// A match already in play on mode PlayOn with every player parked far from the centre.
inline void park_everyone(Match& match) {
  const int per_team = match.config().player.per_team;
  for (int i = 0; i < per_team; ++i) {
    match.place_player(Side::kLeft, i + 1, {-40.0 + 2.5 * i, 30.0});
    match.place_player(Side::kRight, i + 1, {40.0 - 2.5 * i, -30.0});
  }
}

inline void step_seconds(Match& match, double seconds) {
  const int steps = steps_of(seconds, match.config().physics);
  for (int i = 0; i < steps && !match.finished(); ++i) match.step();
}

}  // namespace teamtune::simcore::testing
