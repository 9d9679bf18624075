#include "tuner/validation.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "base/field_error.h"
#include "base/statistics.h"
#include "base/text.h"
#include "process/progress.h"
#include "tuner/run_flags.h"
#include "tuner/stored_run.h"

namespace teamtune::tuner {

ValidationResult validate(db::Writer& writer, std::int64_t run_id, const RunConfig& config,
                          const ValidationRequest& request, execution::MatchExecutor& executor) {
  if (request.matches < 1) {
    throw base::field_error("", kMatchesFlag, std::to_string(request.matches), "must be >= 1");
  }
  const std::vector<MatchSlot> plan =
      match_plan(config.validation_seeds(request.matches), static_cast<int>(config.opponents.size()), request.matches);
  const std::vector<execution::MatchTask> tasks =
      plan_tasks(plan, config.opponents, request.weights, "validation '" + request.label + "'", request.kick_policy);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<execution::MatchOutcome> outcomes = executor.play(config.match_config, tasks);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  db::ValidationRecord record;
  record.label = request.label;
  record.trial_id = request.trial_id;
  if (!request.trial_id) record.weights_json = request.weights.to_json().dump();
  record.wall_seconds = wall;
  std::vector<MatchTerms> terms;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (!outcomes[i].played) {
      const std::string reason = outcomes[i].failures.empty() ? tasks[i].label + ": not played" : outcomes[i].failures.back();
      throw base::Failure("validation '" + request.label + "' failed: " + reason);
    }
    record.matches.push_back(match_row(plan[i], config.opponents[static_cast<std::size_t>(plan[i].opponent)].name,
                                       *outcomes[i].played));
    terms.push_back(match_terms(plan[i], *outcomes[i].played, request.matches));
  }
  ValidationResult result;
  result.label = request.label;
  result.trial_id = request.trial_id;
  result.score = validation_score(terms);
  result.matches = static_cast<int>(record.matches.size());
  result.wall_seconds = wall;
  record.objective = result.score.objective;
  record.standard_error = result.score.standard_error;
  result.validation_id = writer.record_validation(run_id, record);
  return result;
}

namespace {

std::vector<double> goal_differences(const db::StoredValidation& validation) {
  std::vector<double> values;
  for (const db::MatchRow& match : validation.matches) values.push_back(match.goals_for - match.goals_against);
  return values;
}

std::string signed_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%+.2f", value);
  return text;
}

}  // namespace

std::optional<PairedDifference> compare_validations(const db::StoredValidation& a, const db::StoredValidation& b) {
  if (a.matches.size() != b.matches.size() || a.matches.size() < 2) return std::nullopt;
  for (std::size_t i = 0; i < a.matches.size(); ++i) {
    const db::MatchRow& x = a.matches[i];
    const db::MatchRow& y = b.matches[i];
    if (x.seed != y.seed || x.opponent != y.opponent || x.side != y.side) return std::nullopt;
  }
  return paired_difference(goal_differences(a), goal_differences(b));
}

std::string comparison_text(const std::string& a, const std::string& b, const PairedDifference& d) {
  std::string text = a + " - " + b + ": " + signed_text(d.mean) + " goals per match, 95 % interval [" +
                     signed_text(d.low) + ", " + signed_text(d.high) + "] over " + std::to_string(d.matches) +
                     " paired held-out matches: ";
  if (d.significant) return text + (d.mean > 0 ? a + " is better (significant)" : a + " is worse (significant)");
  text += "not significant";
  if (d.matches_needed) {
    text += "; a true difference of this size needs about " + std::to_string(*d.matches_needed) +
            " matches to show (80 % power at the 5 % level)";
  } else {
    text += "; no difference at all on these matches";
  }
  return text;
}

std::vector<std::string> per_opponent_text(const db::StoredValidation& validation, const RunConfig& config) {
  std::vector<std::string> lines;
  for (const agent::TeamSpec& opponent : config.opponents) {
    std::vector<double> values;
    for (const db::MatchRow& match : validation.matches) {
      if (match.opponent == opponent.name) values.push_back(match.goals_for - match.goals_against);
    }
    if (values.empty()) continue;
    const auto [mean, se] = base::mean_and_standard_error(values);
    lines.push_back(opponent.name + " " + process::objective_text(mean, se) + " (" + std::to_string(values.size()) + ")");
  }
  return lines;
}

ReplayPlan replay_plan(const db::TrialDetail& trial, const RunConfig& config) {
  if (trial.matches.empty()) {
    throw std::invalid_argument("trial " + std::to_string(trial.summary.id) + " has no stored matches" +
                                (trial.summary.failure_reason.empty() ? "" : " (it failed: " + trial.summary.failure_reason + ")"));
  }
  const evaluator::Weights weights = weights_of(trial.params, config, "trial " + std::to_string(trial.summary.id));
  ReplayPlan replay;
  for (const db::MatchRow& row : trial.matches) {
    int opponent = -1;
    for (std::size_t i = 0; i < config.opponents.size(); ++i) {
      if (config.opponents[i].name == row.opponent) {
        opponent = static_cast<int>(i);
        break;
      }
    }
    if (opponent < 0) throw std::invalid_argument("trial " + std::to_string(trial.summary.id) + ": opponent '" + row.opponent + "' is not in its run's pool");
    replay.slots.push_back({row.seed, opponent, row.side});
  }
  replay.tasks = plan_tasks(replay.slots, config.opponents, weights, "trial " + std::to_string(trial.summary.number));
  return replay;
}

std::optional<std::string> replay_difference(const execution::MatchTask& task, const db::MatchRow& stored, const db::MatchRow& now) {
  if (now.goals_for == stored.goals_for && now.goals_against == stored.goals_against && now.state_hash == stored.state_hash) {
    return std::nullopt;
  }
  return task.label + ": stored " + std::to_string(stored.goals_for) + "-" + std::to_string(stored.goals_against) +
         " hash " + base::hash_hex(stored.state_hash) + ", now " + std::to_string(now.goals_for) + "-" +
         std::to_string(now.goals_against) + " hash " + base::hash_hex(now.state_hash);
}

ReproduceReport reproduce(const db::TrialDetail& trial, const RunConfig& config, execution::MatchExecutor& executor) {
  const ReplayPlan replay = replay_plan(trial, config);
  const std::vector<execution::MatchOutcome> outcomes = executor.play(config.match_config, replay.tasks);
  ReproduceReport report;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const execution::MatchTask& task = replay.tasks[i];
    if (!outcomes[i].played) {
      report.difference = outcomes[i].failures.empty() ? task.label + ": not played" : outcomes[i].failures.back();
      return report;
    }
    ++report.matches;
    const db::MatchRow& stored = trial.matches[i];
    report.difference = replay_difference(task, stored, match_row(replay.slots[i], stored.opponent, *outcomes[i].played));
    if (report.difference) return report;
  }
  return report;
}

}  // namespace teamtune::tuner
