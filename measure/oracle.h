// The oracle of the coordination metric (docs/DECISION.md, "Coordination"): every n-th
// decision of a decision-layer field player is taken again on the simulator's true
// state, and counted as a hit when the truth would have chosen the same team action.
// It watches the match from outside (simcore::DecisionObserver) and changes nothing in
// it; each check costs one more decision, so not every decision is checked.
#pragma once

#include <array>

#include "agent/team.h"
#include "evaluator/world_situation.h"
#include "simcore/match.h"

namespace teamtune::measure {

class Oracle final : public simcore::DecisionObserver {
 public:
  static constexpr int kDefaultEvery = 10;

  // `every` 0: no checks. Teams without a decision layer are never checked.
  Oracle(const agent::TeamSpec& left, const agent::TeamSpec& right, int every = kDefaultEvery);

  void decided(const simcore::Match& match, int player, const agent::DecisionReport& report) override;
  // Writes the counts into the result's tally (oracle_samples, oracle_hits).
  void add_to(simcore::MatchResult& result) const;

 private:
  std::array<const agent::TeamSpec*, 2> teams_;
  int every_;
  std::array<int, 2> samples_{};
  std::array<int, 2> hits_{};
};

// The world situation s^W of `player` on the simulator's truth, carried forward to t as
// the agents' own predictions are.
evaluator::WorldSituation true_situation(const simcore::Match& match, int player, std::int32_t previous_action,
                                         double t);

}  // namespace teamtune::measure
