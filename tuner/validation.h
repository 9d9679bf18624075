// Held-out validation and reproduction of stored trials (docs/TUNING.md,
// "Validation, best, reproduce").
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "db/records.h"
#include "db/writer.h"
#include "execution/match_executor.h"
#include "tuner/objective.h"
#include "tuner/paired_tests.h"
#include "tuner/run_config.h"

namespace teamtune::tuner {

struct ValidationRequest {
  std::string label;                     // e.g. "best", "default"
  evaluator::Weights weights;
  std::optional<std::int64_t> trial_id;  // the stored trial the weights are from, if any
  int matches = 100;
  std::shared_ptr<const agent::KickPolicy> kick_policy;  // the learned kick (mrb-learned's), or none
};

struct ValidationResult {
  std::string label;
  std::optional<std::int64_t> trial_id;
  std::int64_t validation_id = 0;
  Score score;                           // objective = mean goal difference
  int matches = 0;
  double wall_seconds = 0;
};

// Plays the weights on the run's held-out seeds (disjoint from its training seeds), the
// same opponents, sides and match config, and stores the validation with its matches.
// @throws base::Failure naming the match when one failed twice (nothing stored).
ValidationResult validate(db::Writer& writer, std::int64_t run_id, const RunConfig& config,
                          const ValidationRequest& request, execution::MatchExecutor& executor);

// The held-out comparison of two validations of one run (the same held-out seeds, so
// match i of each met the same seed, opponent and side): a's goal difference minus b's,
// paired by match. Nothing when they did not play the same matches.
std::optional<PairedDifference> compare_validations(const db::StoredValidation& a, const db::StoredValidation& b);

// One line: "best - default: +0.12 goals per match, 95 % interval [-0.05, +0.29] over
// 50 paired matches: not significant; a difference of this size needs about 340 matches"
std::string comparison_text(const std::string& a, const std::string& b, const PairedDifference& difference);

// A validation's mean goal difference against each opponent of the pool, in pool order:
// "chaser +1.20 ± 0.15 (50)".
std::vector<std::string> per_opponent_text(const db::StoredValidation& validation, const RunConfig& config);

// A stored trial's matches as tasks to play again, in stored order, with their slots.
struct ReplayPlan {
  std::vector<MatchSlot> slots;
  std::vector<execution::MatchTask> tasks;
};
// @throws std::invalid_argument when the trial has no matches (a failed trial) or names
// an opponent its run does not have.
ReplayPlan replay_plan(const db::TrialDetail& trial, const RunConfig& config);

// How a match played again differs from the stored one, in score or state hash: "<task
// label>: stored 1-0 hash …, now 0-0 hash …"; nothing when identical.
std::optional<std::string> replay_difference(const execution::MatchTask& task, const db::MatchRow& stored, const db::MatchRow& now);

struct ReproduceReport {
  int matches = 0;                       // matches compared
  std::optional<std::string> difference; // the first, when one differs
};

// Plays a stored trial's matches again and compares each match's score and state hash.
// @throws std::invalid_argument when the trial has no matches (a failed trial) or names
// an opponent its run does not have.
ReproduceReport reproduce(const db::TrialDetail& trial, const RunConfig& config, execution::MatchExecutor& executor);

}  // namespace teamtune::tuner
