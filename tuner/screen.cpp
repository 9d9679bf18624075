#include "tuner/screen.h"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "base/random.h"
#include "evaluator/goal_functions.h"
#include "evaluator/situation.h"
#include "tuner/parameters.h"

namespace teamtune::tuner {

namespace {

constexpr std::uint64_t kDesignStream = 0x5c4ee9;  // the stream of the design's draws

int below(base::Random& random, int n) { return static_cast<int>(random.next() % static_cast<std::uint64_t>(n)); }

}  // namespace

MorrisDesign morris_design(int dimension, int trajectories, int levels, std::uint64_t seed) {
  if (dimension < 1) throw std::invalid_argument("a screen needs at least one weight to vary");
  if (trajectories > 1000) {
    throw std::invalid_argument("--trajectories " + std::to_string(trajectories) + ": at most 1000");
  }
  if (trajectories < 2) {
    throw std::invalid_argument("--trajectories " + std::to_string(trajectories) + ": needs at least 2 (a spread)");
  }
  if (levels < 2 || levels % 2 != 0) {
    throw std::invalid_argument("--levels " + std::to_string(levels) + ": must be even and at least 2");
  }
  MorrisDesign design;
  design.dimension = dimension;
  design.trajectories = trajectories;
  design.levels = levels;
  design.delta = static_cast<double>(levels) / (2.0 * (levels - 1));
  base::Random random(base::derive_seed(seed, kDesignStream));
  const int half = levels / 2;  // levels from which a step of delta up (or down) stays inside
  const auto at = [levels](const std::vector<int>& level) {
    std::vector<double> x;
    for (const int l : level) x.push_back(static_cast<double>(l) / (levels - 1));
    return x;
  };
  for (int t = 0; t < trajectories; ++t) {
    std::vector<int> direction(static_cast<std::size_t>(dimension));
    std::vector<int> level(static_cast<std::size_t>(dimension));
    for (int i = 0; i < dimension; ++i) {
      const bool up = random.next() % 2 == 0;
      direction[static_cast<std::size_t>(i)] = up ? 1 : -1;
      // up: from levels 0 .. p/2 - 1; down: from p/2 .. p - 1; a step is p/2 levels
      level[static_cast<std::size_t>(i)] = below(random, half) + (up ? 0 : half);
    }
    std::vector<int> order(static_cast<std::size_t>(dimension));
    std::iota(order.begin(), order.end(), 0);
    for (int i = dimension - 1; i > 0; --i) {
      std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(below(random, i + 1))]);
    }
    design.points.push_back(at(level));
    design.steps.push_back({-1, 0});
    for (const int i : order) {
      const int d = direction[static_cast<std::size_t>(i)];
      level[static_cast<std::size_t>(i)] += d * half;
      design.points.push_back(at(level));
      design.steps.push_back({i, d});
    }
  }
  return design;
}

std::vector<ElementaryEffects> elementary_effects(const MorrisDesign& design, const std::vector<double>& values) {
  std::vector<std::vector<double>> effects(static_cast<std::size_t>(design.dimension));
  const std::size_t per = static_cast<std::size_t>(design.dimension) + 1;
  for (std::size_t n = 1; n < values.size() && n < design.points.size(); ++n) {
    if (n % per == 0) continue;  // a trajectory's first point
    const MorrisStep& step = design.steps[n];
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
      const double n = static_cast<double>(e.size());
      double sum = 0, abs_sum = 0;
      for (const double v : e) {
        sum += v;
        abs_sum += std::abs(v);
      }
      r.mu = sum / n;
      r.mu_star = abs_sum / n;
      if (e.size() > 1) {
        double squares = 0, abs_squares = 0;
        for (const double v : e) {
          squares += (v - r.mu) * (v - r.mu);
          abs_squares += (std::abs(v) - r.mu_star) * (std::abs(v) - r.mu_star);
        }
        r.sigma = std::sqrt(squares / (n - 1));
        r.mu_star_se = std::sqrt(abs_squares / (n - 1) / n);
      }
    }
    result.push_back(r);
  }
  return result;
}


std::vector<ScreenRow> stored_screen(const db::Reader& reader, std::int64_t run_id, const RunConfig& config) {
  if (!config.screen) throw std::invalid_argument(reader.file().string() + ": run " + std::to_string(run_id) + " is not a screen");
  const ParameterSpace space = config.space();
  const MorrisDesign design = morris_design(space.dimension(), config.screen->trajectories, config.screen->levels, config.seed);
  std::vector<double> values;
  for (const db::TrialSummary& trial : reader.trials(run_id, db::TrialOrder::kNumber)) {
    if (trial.number != static_cast<int>(values.size()) + 1) break;  // a prefix in number order
    values.push_back(trial.objective ? *trial.objective : std::nan(""));
  }
  std::vector<ScreenRow> rows;
  for (const ElementaryEffects& e : elementary_effects(design, values)) {
    const Coordinate& c = space.coordinates()[static_cast<std::size_t>(e.coordinate)];
    rows.push_back({evaluator::situation_name(c.situation), evaluator::goal_name(c.goal), e, 0});
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const ScreenRow& a, const ScreenRow& b) { return a.effects.mu_star > b.effects.mu_star; });
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i].rank = static_cast<int>(i) + 1;
  return rows;
}

}  // namespace teamtune::tuner
