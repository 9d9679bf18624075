// The objective of a trial (docs/TUNING.md, "Objective"): K matches of the tuned team on
// the run's fixed seeds against the opponent pool on both sides (common random numbers),
// scored as
//
//   f = (1/K) sum_k [ d_k + t_k / (4K) ]
//
// with d_k the tuned team's goal difference in match k and t_k its possession minus the
// opponent's (shares of play-on time, so t_k in [-1, 1]). The tie-break term lies in
// [-1/(4K), 1/(4K)]: trials with the same goal difference are ordered by possession,
// and no possession can make up a goal (that takes 1/K). Short matches end 0-0 often;
// without the term the objective would be flat over most of the space.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "db/records.h"
#include "tuner/match_executor.h"
#include "tuner/run_config.h"

namespace teamtune::tuner {

// The tuned team's name in its matches.
inline constexpr const char* kTunedTeam = "tuned";

// The tasks of one trial or validation: `weights` on `plan`; labels start with `what`
// (e.g. "trial 12").
std::vector<MatchTask> plan_tasks(const std::vector<MatchSlot>& plan, const std::vector<agent::TeamSpec>& opponents,
                                  const evaluator::Weights& weights, const std::string& what);

// A played match as the database stores it (from the tuned team's side).
db::MatchRow match_row(const MatchSlot& slot, const std::string& opponent, const PlayedMatch& played);
// Its possession difference t_k.
double possession_difference(const MatchSlot& slot, const PlayedMatch& played);

struct Score {
  double objective = 0;
  std::optional<double> standard_error;  // of the objective; absent with one match
  double mean_goal_difference = 0;
  double mean_possession_difference = 0;
};

// The training objective f above, over the matches in plan order.
Score trial_score(std::span<const db::MatchRow> rows, std::span<const double> possession_differences);
// Validation: the mean goal difference alone, with its standard error.
Score validation_score(std::span<const db::MatchRow> rows, std::span<const double> possession_differences);

// Mean and standard error (sample standard deviation / sqrt(n)) of `values`.
std::pair<double, std::optional<double>> mean_and_standard_error(std::span<const double> values);

}  // namespace teamtune::tuner
