#include "tuner/objective.h"

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "base/field_error.h"
#include "base/files.h"
#include "base/statistics.h"
#include "simcore/match_result.h"

namespace teamtune::tuner {

std::vector<execution::MatchTask> plan_tasks(const std::vector<MatchSlot>& plan, const std::vector<agent::TeamSpec>& opponents,
                                  const evaluator::Weights& weights, const std::string& what,
                                  std::shared_ptr<const agent::KickPolicy> kick) {
  const agent::TeamSpec tuned{kTunedTeam, true, weights, std::move(kick)};
  std::vector<execution::MatchTask> tasks;
  tasks.reserve(plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const MatchSlot& slot = plan[i];
    const agent::TeamSpec& opponent = opponents.at(static_cast<std::size_t>(slot.opponent));
    execution::MatchTask task;
    task.seed = slot.seed;
    task.left = slot.side == db::Side::kLeft ? tuned : opponent;
    task.right = slot.side == db::Side::kLeft ? opponent : tuned;
    task.label = what + " match " + std::to_string(i + 1) + " (seed " + std::to_string(slot.seed) + ", " + opponent.name +
                 ", tuned " + std::string(db::to_string(slot.side)) + ")";
    tasks.push_back(std::move(task));
  }
  return tasks;
}

db::MatchRow match_row(const MatchSlot& slot, const std::string& opponent, const execution::PlayedMatch& played) {
  const int ours = slot.side == db::Side::kLeft ? 0 : 1;
  db::MatchRow row;
  row.seed = slot.seed;
  row.opponent = opponent;
  row.side = slot.side;
  row.goals_for = played.score[ours];
  row.goals_against = played.score[1 - ours];
  row.state_hash = played.hash;
  row.stats_json = played.stats_json;
  row.wall_seconds = played.wall_seconds;
  return row;
}

double possession_difference(const MatchSlot& slot, const execution::PlayedMatch& played) {
  const int ours = slot.side == db::Side::kLeft ? 0 : 1;
  return played.stats.possession[ours] - played.stats.possession[1 - ours];
}

MatchTerms match_terms(const MatchSlot& slot, const execution::PlayedMatch& played, int matches_in_trial) {
  const std::size_t ours = slot.side == db::Side::kLeft ? 0 : 1;
  const std::size_t theirs = 1 - ours;
  MatchTerms terms{};
  const auto set = [&terms](Term term, double value) { terms[static_cast<std::size_t>(term)] = value; };
  set(Term::kGoals, played.score[ours] - played.score[theirs]);
  set(Term::kExpectedGoals, played.stats.expected_goals[ours] - played.stats.expected_goals[theirs]);
  set(Term::kShotsOnTarget, played.stats.shots_on_target[ours] - played.stats.shots_on_target[theirs]);
  set(Term::kTerritory, played.stats.attacking_third[ours] - played.stats.attacking_third[theirs]);
  const double possession = possession_difference(slot, played);
  set(Term::kPossession, possession);
  set(Term::kTieBreak, possession / (4 * static_cast<double>(matches_in_trial)));
  return terms;
}

MatchTerms stored_match_terms(const db::MatchRow& match, int matches_in_trial, const std::string& file) {
  execution::PlayedMatch played;
  const std::size_t ours = match.side == db::Side::kLeft ? 0 : 1;
  played.score[ours] = match.goals_for;
  played.score[1 - ours] = match.goals_against;
  const std::string source = file + ": match of seed " + std::to_string(match.seed) + " against " + match.opponent;
  const nlohmann::json stats = base::parse_json_text(match.stats_json, source + ": matches.stats_json");
  try {
    played.stats = simcore::read_stats_summary(stats);
  } catch (const nlohmann::json::exception&) {
    throw base::field_error(source, "matches.stats_json", base::shown_json(stats),
                            "must give left and right their possession, expected_goals, attacking_third and "
                            "shots_on_target as numbers");
  }
  return match_terms({match.seed, 0, match.side}, played, matches_in_trial);
}

nlohmann::json terms_json(const MatchTerms& terms) {
  nlohmann::json out = nlohmann::json::object();
  for (int t = 0; t < kTermCount; ++t) out[term_name(static_cast<Term>(t))] = terms[static_cast<std::size_t>(t)];
  return out;
}

namespace {

MatchTerms term_means(std::span<const MatchTerms> matches) {
  MatchTerms sums{};
  for (const MatchTerms& match : matches) {
    for (std::size_t t = 0; t < sums.size(); ++t) sums[t] += match[t];
  }
  for (double& sum : sums) sum /= static_cast<double>(matches.size());
  return sums;
}

Score score_of(std::span<const MatchTerms> matches, const std::vector<double>& values) {
  Score result;
  const base::MeanAndError objective = base::mean_and_standard_error(values);
  result.objective = objective.mean;
  result.standard_error = objective.standard_error;
  result.term_means = term_means(matches);
  result.mean_goal_difference = result.term_means[static_cast<std::size_t>(Term::kGoals)];
  result.mean_possession_difference = result.term_means[static_cast<std::size_t>(Term::kPossession)];
  return result;
}

}  // namespace

Score trial_score(const Objective& objective, std::span<const MatchTerms> matches) {
  if (matches.empty()) throw std::invalid_argument("score: no matches");
  std::vector<double> values;
  values.reserve(matches.size());
  for (const MatchTerms& match : matches) values.push_back(objective.value(match));
  return score_of(matches, values);
}

Score validation_score(std::span<const MatchTerms> matches) {
  if (matches.empty()) throw std::invalid_argument("score: no matches");
  std::vector<double> values;
  values.reserve(matches.size());
  for (const MatchTerms& match : matches) values.push_back(match[static_cast<std::size_t>(Term::kGoals)]);
  return score_of(matches, values);
}

}  // namespace teamtune::tuner
