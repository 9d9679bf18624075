#include "tuner/run_config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "base/field_error.h"
#include "base/text.h"
#include "tuner/match_plan.h"
#include "tuner/morris.h"
#include "tuner/run_flags.h"
#include "tuner/search.h"

namespace teamtune::tuner {

std::vector<std::string> RunConfig::default_opponent_names() { return {"mrb", "chaser"}; }

std::vector<agent::TeamSpec> RunConfig::default_opponents() {
  std::vector<agent::TeamSpec> teams;
  for (const std::string& name : default_opponent_names()) teams.push_back(agent::parse_team_spec(name));
  return teams;
}

ParameterSpace RunConfig::space() const { return ParameterSpace(start, situations, goals, lower, upper); }

std::vector<std::vector<double>> RunConfig::screen_points() const {
  if (!screen) return {};
  const MorrisDesign design = morris_design(space().dimension(), screen->trajectories, screen->levels, seed);
  std::vector<std::vector<double>> points;
  for (const std::vector<double>& unit : design.points) {
    std::vector<double> x;
    for (const double u : unit) x.push_back(lower + u * (upper - lower));
    points.push_back(std::move(x));
  }
  return points;
}

std::vector<std::vector<double>> RunConfig::sweep_points() const {
  std::vector<std::vector<double>> points{{}};
  for (const SweepAxis& axis : sweep) {
    std::vector<std::vector<double>> longer;
    for (const std::vector<double>& prefix : points) {
      for (const double value : axis.values) {
        longer.push_back(prefix);
        longer.back().push_back(value);
      }
    }
    points = std::move(longer);
  }
  return sweep.empty() ? std::vector<std::vector<double>>{} : points;
}

evaluator::Weights RunConfig::sweep_weights(const std::vector<double>& point) const {
  evaluator::Weights weights = start;
  for (std::size_t i = 0; i < sweep.size() && i < point.size(); ++i) weights.set(sweep[i].situation, sweep[i].goal, point[i]);
  return weights;
}

void RunConfig::check() const {
  const bool search = !is_sweep() && !is_screen();
  if (search) {
    check_algorithm(algorithm, kAlgorithmFlag);
    if (needs_local_algorithm(algorithm)) check_local_algorithm(local_algorithm, kLocalAlgorithmFlag);
  }
  if (matches < 1) throw base::field_error("", kMatchesFlag, std::to_string(matches), "K must be >= 1");
  if (validation_matches < 0) {
    throw base::field_error("", kValidationMatchesFlag, std::to_string(validation_matches), "must be >= 0");
  }
  if (opponents.empty()) throw std::invalid_argument(std::string(kOpponentsFlag) + ": the pool needs at least one team");
  if (seed >= kSeedLimit) throw base::field_error("", kSeedFlag, std::to_string(seed), "must be below 2^63");
  if (first_seed >= kSeedLimit - static_cast<std::uint64_t>(matches)) {
    throw base::field_error("", kFirstSeedFlag, std::to_string(first_seed), "training seeds must be below 2^63");
  }
  if (!(std::isfinite(initial_step) && initial_step > 0)) {
    throw base::field_error("", kInitialStepFlag, base::exact_text(initial_step), "must be > 0");
  }
  if (stopping.max_evals && *stopping.max_evals < 1) {
    throw base::field_error("", kMaxEvalsFlag, std::to_string(*stopping.max_evals), "must be >= 1");
  }
  auto positive = [](const std::optional<double>& value, const char* flag) {
    if (value && !(std::isfinite(*value) && *value > 0)) {
      throw base::field_error("", flag, base::exact_text(*value), "must be > 0");
    }
  };
  positive(stopping.max_time_seconds, kMaxTimeFlag);
  positive(stopping.ftol_rel, kFtolRelFlag);
  positive(stopping.ftol_abs, kFtolAbsFlag);
  positive(stopping.xtol_rel, kXtolRelFlag);
  positive(stopping.xtol_abs, kXtolAbsFlag);
  if (stopping.stopval && !std::isfinite(*stopping.stopval)) {
    throw std::invalid_argument(std::string(kStopvalFlag) + ": must be finite");
  }
  if (stopping.max_matches && *stopping.max_matches < 1) {
    throw base::field_error("", kMaxMatchesFlag, std::to_string(*stopping.max_matches), "must be >= 1");
  }
  if (population && *population < 5) {
    throw base::field_error("", kPopulationFlag, std::to_string(*population), "CMA-ES needs at least 5");
  }
  if (population && algorithm != kCmaesAlgorithm) {
    throw base::field_error("", kPopulationFlag, std::to_string(*population), "only CMAES has a population");
  }
  check_race();
  if (is_sweep() && is_screen()) throw std::invalid_argument("a run is a sweep or a screen, not both");
  if (is_sweep()) {
    check_sweep();
  } else {
    (void)space();
    if (is_screen()) check_screen();
  }
  (void)validation_seeds(validation_matches);
  if (search) check_stopping_rules(algorithm, stopping);
}

void RunConfig::check_screen() const {
  if (algorithm != kScreenAlgorithm) {
    throw std::invalid_argument("a screen's algorithm is " + std::string(kScreenAlgorithm) + ", not '" + algorithm + "'");
  }
  const int dimension = space().dimension();
  (void)morris_design(dimension, screen->trajectories, screen->levels, seed);  // its own checks
  const std::int64_t points = static_cast<std::int64_t>(screen->trajectories) * (dimension + 1);
  check_every_point_played("screen", points,
                           "the screen's " + std::to_string(screen->trajectories) + " trajectories x " +
                               std::to_string(dimension + 1) + " points",
                           "fewer trajectories, fewer weights");
}

void RunConfig::check_sweep() const {
  if (algorithm != kSweepAlgorithm) {
    throw std::invalid_argument("a sweep's algorithm is " + std::string(kSweepAlgorithm) + ", not '" + algorithm + "'");
  }
  if (sweep.size() > static_cast<std::size_t>(kMaxSweepAxes)) {
    throw base::field_error("", kWeightFlag, std::to_string(sweep.size()) + " weights", "a sweep varies one or two");
  }
  if (sweep.size() == 2 && sweep[0].situation == sweep[1].situation && sweep[0].goal == sweep[1].goal) {
    throw std::invalid_argument(std::string(kWeightFlag) + ": " + weight_name(sweep[0].situation, sweep[0].goal) +
                                " is given twice");
  }
  for (const SweepAxis& axis : sweep) {
    const bool values_ok = axis.values.size() >= 2 && std::all_of(axis.values.begin(), axis.values.end(), [](double v) {
                             return std::isfinite(v) && v >= 0;
                           });
    if (!values_ok) {
      throw std::invalid_argument(std::string(kWeightFlag) + " " + weight_name(axis.situation, axis.goal) +
                                  ": needs at least 2 values, each a finite weight >= 0");
    }
  }
  const std::int64_t points = static_cast<std::int64_t>(sweep_points().size());
  check_every_point_played("sweep", points, std::to_string(points) + " points", "fewer points");
}

// A sweep or screen plays all of its `points`, each on the run's matches: no race, no
// population, its size as max_evals, within --max-matches, no other stopping rule.
void RunConfig::check_every_point_played(const std::string& kind, std::int64_t points, const std::string& design,
                                         const std::string& smaller) const {
  if (race) throw std::invalid_argument(std::string(kRaceFlag) + ": a " + kind + " plays all of its points, it does not race");
  if (population) throw std::invalid_argument(std::string(kPopulationFlag) + ": a " + kind + " has no population");
  if (!stopping.max_evals || *stopping.max_evals != points) {
    throw std::invalid_argument("a " + kind + " of " + std::to_string(points) + " points plays " +
                                std::to_string(points) + " trials (stopping.max_evals)");
  }
  if (stopping.max_matches && points * matches > *stopping.max_matches) {
    throw base::field_error("", kMaxMatchesFlag, std::to_string(*stopping.max_matches),
                            design + " x " + std::to_string(matches) + " matches need " +
                                std::to_string(points * matches) + " matches: " + smaller + ", fewer " + kMatchesFlag +
                                " or a larger budget");
  }
  if (stopping.max_time_seconds || stopping.stopval || stopping.ftol_rel || stopping.ftol_abs || stopping.xtol_rel ||
      stopping.xtol_abs) {
    throw std::invalid_argument("a " + kind + " plays all of its points: it takes no stopping rule but " + kMaxMatchesFlag);
  }
}

void RunConfig::check_race() const {
  const int blocks = race ? race->max_blocks : 1;
  const std::vector<std::uint64_t> last_block = block_seeds(blocks - 1);
  if (last_block.back() >= kSeedLimit) {
    throw std::invalid_argument(std::string(kRaceMaxBlocksFlag) + ": training seeds must be below 2^63");
  }
  if (validation_matches > 0 && seed_ranges_overlap(first_seed, last_block.back(), validation_first_seed,
                                                    validation_first_seed + static_cast<std::uint64_t>(validation_matches))) {
    throw base::field_error("", kValidationFirstSeedFlag, std::to_string(validation_first_seed),
                            "the held-out seeds must not meet the training blocks' seeds " + std::to_string(first_seed) +
                                ".." + std::to_string(last_block.back()));
  }
  if (!race) return;
  const RaceRules& rules = *race;
  if (!(rules.level > 0 && rules.level <= 0.5)) {
    throw base::field_error("", kRaceFlag, base::exact_text(rules.level), "the level must be in (0, 0.5]");
  }
  if (rules.max_blocks < 1) {
    throw base::field_error("", kRaceMaxBlocksFlag, std::to_string(rules.max_blocks), "must be >= 1");
  }
  if (rules.final_candidates < 1) {
    throw base::field_error("", kFinalCandidatesFlag, std::to_string(rules.final_candidates), "must be >= 1");
  }
  if (rules.final_blocks < 1) {
    throw base::field_error("", kFinalBlocksFlag, std::to_string(rules.final_blocks), "must be >= 1");
  }
  const std::uint64_t final_last = final_block_seeds(rules.final_blocks - 1).back();
  if (final_last >= kSeedLimit) {
    throw std::invalid_argument(std::string(kFinalFirstSeedFlag) + ": final race seeds must be below 2^63");
  }
  if (seed_ranges_overlap(rules.first_seed, final_last, first_seed, last_block.back())) {
    throw base::field_error("", kFinalFirstSeedFlag, std::to_string(rules.first_seed),
                            "the final race's seeds must not meet the training blocks' seeds");
  }
  if (validation_matches > 0 && seed_ranges_overlap(rules.first_seed, final_last, validation_first_seed,
                                                    validation_first_seed + static_cast<std::uint64_t>(validation_matches))) {
    throw base::field_error("", kFinalFirstSeedFlag, std::to_string(rules.first_seed),
                            "the final race's seeds must not meet the held-out seeds");
  }
}

}  // namespace teamtune::tuner
