// The objective of a trial (docs/TUNING.md, "Objective"): K matches of the tuned team on
// the run's fixed seeds against the opponent pool on both sides (common random numbers),
// scored as the mean over the matches of a weighted sum of terms, each taken from the
// tuned team's side:
//
//   f = (1/K) sum_k sum_t w_t x_{t,k}
//
// The terms are the goal difference (the truth, always reported), the expected-goals
// difference (measure/shot_quality.h), the difference of shot attempts on target, of
// territory (the share of play-on time with the ball in the attacking third) and of
// possession, and the legacy tie-break, the possession difference / (4K): with weight
// 1 beside goals at weight 1 it orders trials of equal goal difference by possession,
// and no possession can make up a goal (that takes 1/K).
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "db/records.h"
#include "execution/match_executor.h"
#include "tuner/match_plan.h"
#include "tuner/run_config.h"
#include "tuner/terms.h"

namespace teamtune::tuner {

// The tuned team's name in its matches.
inline constexpr const char* kTunedTeam = "tuned";

// The tasks of one trial or validation: `weights` on `plan` (their kick_to approaching by
// `kick`, when given: agent/team.h); labels start with `what` (e.g. "trial 12").
std::vector<execution::MatchTask> plan_tasks(const std::vector<MatchSlot>& plan, const std::vector<agent::TeamSpec>& opponents,
                                  const evaluator::Weights& weights, const std::string& what,
                                  std::shared_ptr<const agent::KickPolicy> kick = nullptr);

// A played match as the database stores it (from the tuned team's side).
db::MatchRow match_row(const MatchSlot& slot, const std::string& opponent, const execution::PlayedMatch& played);
// Its possession difference.
double possession_difference(const MatchSlot& slot, const execution::PlayedMatch& played);
// Its terms, from the tuned team's side; the tie-break needs the trial's match count K.
MatchTerms match_terms(const MatchSlot& slot, const execution::PlayedMatch& played, int matches_in_trial);
// The same of a stored match (its goals and statistics), bit for bit what match_terms
// gave when it was played; `file` is the database, for messages.
// @throws std::invalid_argument when its statistics are not JSON or lack a term.
MatchTerms stored_match_terms(const db::MatchRow& match, int matches_in_trial, const std::string& file);
// {"goals": ..., "xg": ..., ...}: every term by name
nlohmann::json terms_json(const MatchTerms& terms);

struct Score {
  double objective = 0;
  std::optional<double> standard_error;  // of the objective; absent with one match
  double mean_goal_difference = 0;
  double mean_possession_difference = 0;
  MatchTerms term_means{};               // each term's mean over the matches
};

// The objective over the matches (in plan order).
Score trial_score(const Objective& objective, std::span<const MatchTerms> matches);
// Validation: the mean goal difference alone, with its standard error.
Score validation_score(std::span<const MatchTerms> matches);

}  // namespace teamtune::tuner
