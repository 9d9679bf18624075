// The kick task's evaluation (`teamtune learn evaluate-kick`; docs/LEARNING.md, "The kick
// task"): still and rolling balls at vision noise x1 and x10, the hand-coded kick_to and,
// given a policy, the learned approach, each row on the same held-out starts (the seed's),
// so that the rows differ only by ball speed and noise, and the approaches only by their
// approach. A still-ball row also has each approach's floor: a perfect player's mean time
// on the starts it kicked from.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <vector>

#include "agent/kick_policy.h"
#include "learning/kick_task.h"

namespace teamtune::learning {

struct KickEvaluationRow {
  bool still = true;  // the ball at rest at the start, else rolling
  double noise = 1;   // vision noise multiplier
  KickSummary hand_coded;
  std::optional<KickSummary> learned;       // with a policy
  std::optional<double> hand_coded_floor;   // s, still balls (mean_still_kick_floor)
  std::optional<double> learned_floor;      // s, still balls with a policy

  const char* ball() const { return still ? "still" : "rolling"; }
  // {"ball", "noise", "hand_coded": KickSummary::to_json() (with "floor_mean_time" for a
  // still ball), "learned": the same, with a policy}
  nlohmann::json to_json() const;
};

// Told as a row starts to play, before its episodes.
using KickEvaluationProgress = std::function<void(const KickEvaluationRow&)>;

// The four rows, in the order still x1, rolling x1, still x10, rolling x10, of `episodes`
// held-out episodes each; `policy` may be null (the hand-coded kick_to alone).
std::vector<KickEvaluationRow> evaluate_kick_rows(const std::shared_ptr<const agent::KickPolicy>& policy,
                                                  std::uint64_t seed, int episodes,
                                                  const KickEvaluationProgress& progress = {});

}  // namespace teamtune::learning
