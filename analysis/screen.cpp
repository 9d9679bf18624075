#include "analysis/screen.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "base/statistics.h"
#include "evaluator/goal_functions.h"
#include "evaluator/situation.h"
#include "tuner/parameters.h"

namespace teamtune::analysis {

std::vector<ElementaryEffects> elementary_effects(const tuner::MorrisDesign& design, const std::vector<double>& values) {
  std::vector<std::vector<double>> effects(static_cast<std::size_t>(design.dimension));
  const std::size_t per = static_cast<std::size_t>(design.dimension) + 1;
  for (std::size_t n = 1; n < values.size() && n < design.points.size(); ++n) {
    if (n % per == 0) continue;  // a trajectory's first point
    const tuner::MorrisStep& step = design.steps[n];
    if (!std::isfinite(values[n]) || !std::isfinite(values[n - 1])) continue;  // a failed trial
    effects[static_cast<std::size_t>(step.coordinate)].push_back((values[n] - values[n - 1]) / (step.direction * design.delta));
  }
  std::vector<ElementaryEffects> result;
  for (int i = 0; i < design.dimension; ++i) {
    const std::vector<double>& e = effects[static_cast<std::size_t>(i)];
    ElementaryEffects r;
    r.coordinate = i;
    r.effects = static_cast<int>(e.size());
    if (!e.empty()) {
      std::vector<double> sizes(e.size());
      std::transform(e.begin(), e.end(), sizes.begin(), [](double v) { return std::abs(v); });
      r.mu = base::mean(e);
      r.mu_star = base::mean(sizes);
      if (e.size() > 1) {
        r.sigma = base::standard_deviation(e, r.mu);
        r.mu_star_se = base::standard_error(sizes, r.mu_star);
      }
    }
    result.push_back(r);
  }
  return result;
}

std::vector<ScreenRow> stored_screen(const db::Reader& reader, std::int64_t run_id, const tuner::RunConfig& config) {
  if (!config.screen) throw std::invalid_argument(reader.file().string() + ": run " + std::to_string(run_id) + " is not a screen");
  const tuner::ParameterSpace space = config.space();
  const tuner::MorrisDesign design = tuner::morris_design(space.dimension(), config.screen->trajectories, config.screen->levels, config.seed);
  std::vector<double> values;
  for (const db::TrialSummary& trial : reader.trials(run_id, db::TrialOrder::kNumber)) {
    if (trial.number != static_cast<int>(values.size()) + 1) break;  // a prefix in number order
    values.push_back(trial.objective ? *trial.objective : std::nan(""));
  }
  std::vector<ScreenRow> rows;
  for (const ElementaryEffects& e : elementary_effects(design, values)) {
    const tuner::Coordinate& c = space.coordinates()[static_cast<std::size_t>(e.coordinate)];
    rows.push_back({evaluator::situation_name(c.situation), evaluator::goal_name(c.goal), e, 0});
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const ScreenRow& a, const ScreenRow& b) { return a.effects.mu_star > b.effects.mu_star; });
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].rank = static_cast<int>(i) + 1;
  return rows;
}

}  // namespace teamtune::analysis
