#include "analysis/sweep.h"

#include <stdexcept>

#include "tuner/objective.h"
#include "tuner/terms.h"

namespace teamtune::analysis {

SweepResponse stored_sweep(const db::Reader& reader, std::int64_t run_id, const tuner::RunConfig& config) {
  if (!config.is_sweep()) throw std::invalid_argument(reader.file().string() + ": run " + std::to_string(run_id) + " is not a sweep");
  constexpr tuner::Term kShown[] = {tuner::Term::kGoals, tuner::Term::kExpectedGoals, tuner::Term::kShotsOnTarget, tuner::Term::kTerritory, tuner::Term::kPossession};
  SweepResponse response;
  response.measures.push_back("objective");
  for (const tuner::Term term : kShown) response.measures.emplace_back(tuner::term_name(term));
  const std::vector<std::vector<double>> grid = config.sweep_points();
  // each point's value of every measure per match, in plan order (the same matches for all)
  std::vector<std::vector<std::vector<double>>> values;
  for (const db::TrialSummary& trial : reader.trials(run_id, db::TrialOrder::kNumber)) {
    if (trial.number < 1 || trial.number > static_cast<int>(grid.size())) continue;
    SweepPoint point;
    point.number = trial.number;
    point.trial_id = trial.id;
    point.x = grid[static_cast<std::size_t>(trial.number - 1)];
    point.status = trial.status;
    point.matches = trial.match_count;
    std::vector<std::vector<double>> per_measure(response.measures.size());
    if (trial.status == db::TrialStatus::kOk) {
      const std::optional<db::TrialDetail> detail = reader.trial(trial.id);
      for (const db::MatchRow& match : detail ? detail->matches : std::vector<db::MatchRow>{}) {
        const tuner::MatchTerms t = tuner::stored_match_terms(match, config.matches, reader.file().string());
        per_measure[0].push_back(config.objective.value(t));
        for (std::size_t k = 0; k < std::size(kShown); ++k) per_measure[k + 1].push_back(t[static_cast<std::size_t>(kShown[k])]);
      }
    }
    response.points.push_back(std::move(point));
    values.push_back(std::move(per_measure));
  }
  // the reference: the played point nearest the start weights, each axis in units of its range
  const auto distance = [&](const SweepPoint& p) {
    double d = 0;
    for (std::size_t a = 0; a < config.sweep.size(); ++a) {
      const tuner::SweepAxis& axis = config.sweep[a];
      const double off = (p.x[a] - config.start.get(axis.situation, axis.goal)) / (axis.values.back() - axis.values.front());
      d += off * off;
    }
    return d;
  };
  std::optional<std::size_t> reference;
  for (std::size_t i = 0; i < response.points.size(); ++i) {
    if (values[i][0].empty()) continue;
    if (!reference || distance(response.points[i]) < distance(response.points[*reference])) reference = i;
  }
  if (reference) response.reference = response.points[*reference].number;
  for (std::size_t i = 0; i < response.points.size(); ++i) {
    SweepPoint& point = response.points[i];
    if (values[i][0].empty()) continue;
    for (std::size_t m = 0; m < response.measures.size(); ++m) {
      point.measures.push_back(base::mean_band(values[i][m]));
      std::optional<base::Band> difference;
      if (reference && values[*reference][m].size() == values[i][m].size()) {
        std::vector<double> paired(values[i][m].size());
        for (std::size_t j = 0; j < paired.size(); ++j) paired[j] = values[i][m][j] - values[*reference][m][j];
        difference = base::mean_band(paired);
      }
      point.differences.push_back(difference);
    }
  }
  return response;
}

}  // namespace teamtune::analysis
