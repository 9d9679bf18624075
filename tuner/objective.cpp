#include "tuner/objective.h"

#include <cmath>
#include <stdexcept>
#include <tuple>

namespace teamtune::tuner {

std::vector<MatchTask> plan_tasks(const std::vector<MatchSlot>& plan, const std::vector<agent::TeamSpec>& opponents,
                                  const evaluator::Weights& weights, const std::string& what) {
  const agent::TeamSpec tuned{kTunedTeam, true, weights};
  std::vector<MatchTask> tasks;
  tasks.reserve(plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const MatchSlot& slot = plan[i];
    const agent::TeamSpec& opponent = opponents.at(static_cast<std::size_t>(slot.opponent));
    MatchTask task;
    task.seed = slot.seed;
    task.left = slot.side == db::Side::kLeft ? tuned : opponent;
    task.right = slot.side == db::Side::kLeft ? opponent : tuned;
    task.label = what + " match " + std::to_string(i + 1) + " (seed " + std::to_string(slot.seed) + ", " + opponent.name +
                 ", tuned " + std::string(db::to_string(slot.side)) + ")";
    tasks.push_back(std::move(task));
  }
  return tasks;
}

db::MatchRow match_row(const MatchSlot& slot, const std::string& opponent, const PlayedMatch& played) {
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

double possession_difference(const MatchSlot& slot, const PlayedMatch& played) {
  const int ours = slot.side == db::Side::kLeft ? 0 : 1;
  return played.possession[ours] - played.possession[1 - ours];
}

std::pair<double, std::optional<double>> mean_and_standard_error(std::span<const double> values) {
  if (values.empty()) throw std::invalid_argument("no values to average");
  double sum = 0;
  for (const double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) return {mean, std::nullopt};
  double squares = 0;
  for (const double v : values) squares += (v - mean) * (v - mean);
  const double n = static_cast<double>(values.size());
  return {mean, std::sqrt(squares / (n - 1) / n)};
}

namespace {

Score score(std::span<const db::MatchRow> rows, std::span<const double> possession, bool tie_break) {
  if (rows.size() != possession.size() || rows.empty()) throw std::invalid_argument("score: no matches");
  const double k = static_cast<double>(rows.size());
  std::vector<double> values;
  std::vector<double> goals;
  double possession_sum = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double d = rows[i].goals_for - rows[i].goals_against;
    goals.push_back(d);
    possession_sum += possession[i];
    values.push_back(tie_break ? d + possession[i] / (4 * k) : d);
  }
  Score result;
  std::tie(result.objective, result.standard_error) = mean_and_standard_error(values);
  result.mean_goal_difference = mean_and_standard_error(goals).first;
  result.mean_possession_difference = possession_sum / k;
  return result;
}

}  // namespace

Score trial_score(std::span<const db::MatchRow> rows, std::span<const double> possession_differences) {
  return score(rows, possession_differences, true);
}

Score validation_score(std::span<const db::MatchRow> rows, std::span<const double> possession_differences) {
  return score(rows, possession_differences, false);
}

}  // namespace teamtune::tuner
