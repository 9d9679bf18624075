// A sweep's axes (docs/ANALYSIS.md, "Sweeps") and the names of single weights they use:
// a sweep is a run whose trials are the points of a grid of one or two weights around the
// start weights, every other weight as in the start, every point on the same training
// matches. Its algorithm is SWEEP.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "evaluator/goal_functions.h"
#include "evaluator/situation.h"

namespace teamtune::tuner {

inline constexpr const char* kSweepAlgorithm = "SWEEP";
inline constexpr int kMaxSweepAxes = 2;
inline constexpr int kMaxSweepValues = 1000;  // per axis

struct SweepAxis {
  evaluator::TacticalSituation situation{};
  evaluator::GoalId goal{};
  std::vector<double> values;  // the weight's values, in the weights file's units
  bool operator==(const SweepAxis& other) const = default;
};

// "ours_attack.shot_chance": a situation and goal function by name; `flag` names the
// option in the message of an unknown one, which lists the valid names.
std::pair<evaluator::TacticalSituation, evaluator::GoalId> parse_weight_name(std::string_view text,
                                                                               std::string_view flag);
std::string weight_name(evaluator::TacticalSituation situation, evaluator::GoalId goal);
// "ours_attack.shot_chance=0:2:9": the weight and FROM:TO:N, N >= 2 values evenly spaced
// from FROM to TO (both included, FROM < TO, both >= 0).
SweepAxis parse_sweep_axis(std::string_view text, std::string_view flag);

}  // namespace teamtune::tuner
