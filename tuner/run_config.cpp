#include "tuner/run_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>

#include "base/field_error.h"
#include "base/files.h"
#include "base/json_fields.h"
#include "base/text.h"
#include "measure/shot_quality.h"
#include "tuner/morris.h"

namespace teamtune::tuner {

using nlohmann::json;

namespace {

constexpr std::uint64_t kSeedLimit = std::uint64_t{1} << 63;

// Names of catalogue entries (situations, goals) as a JSON array of strings.
template <class Fields, class Items, class Name, class Parse>
void bind_names(Fields& f, std::string_view key, Items& items, Name name, Parse parse) {
  std::vector<std::string> names;
  if constexpr (!Fields::kReading) {
    for (const auto item : items) names.emplace_back(name(item));
  }
  f.field(key, names, base::kRequired);
  if constexpr (Fields::kReading) items = parse(names, f.source() + ": " + f.path(key));
}

std::string known_terms() {
  std::string list;
  for (int t = 0; t < kTermCount; ++t) list += (list.empty() ? "" : ", ") + std::string(term_name(static_cast<Term>(t)));
  return list;
}

// Version 2: the weights of the terms the objective uses ({"xg": 1, "goals": 0.5}), and
// the shot-quality model's identity when it weighs expected goals. Version 1 had one
// objective, named by its definition.
template <class Fields, class Config>
void bind_objective_terms(Fields& f, Config& c, int version) {
  if (version == 1) {
    f.constant("definition", std::string(kLegacyObjectiveDefinition),
               "another objective than this teamtune's (" + std::string(kLegacyObjectiveDefinition) + ")");
    if constexpr (Fields::kReading) c.objective = Objective::legacy();
    return;
  }
  // a term the stored run does not name has weight 0, not the default objective's
  if constexpr (Fields::kReading) c.objective.weights.fill(0);
  f.section(
      "terms",
      [&] {
        for (int t = 0; t < kTermCount; ++t) {
          if constexpr (!Fields::kReading) {
            if (c.objective.weights[static_cast<std::size_t>(t)] == 0) continue;
          }
          f.field(term_name(static_cast<Term>(t)), c.objective.weights[static_cast<std::size_t>(t)]);
        }
      },
      base::kRequired, "unknown term (expected one of: " + known_terms() + ")");
  std::optional<std::string> model;
  if (c.objective.uses(Term::kExpectedGoals)) model = measure::ShotQualityModel::standard().identity();
  if constexpr (Fields::kReading) {
    std::optional<std::string> stored;
    f.field("shot_quality", stored, base::kRequired);
    if (stored != model) {
      f.fail("shot_quality", model ? "the run weighs expected goals by another shot-quality model than this teamtune's (" +
                                         *model + ")"
                                   : "names a shot-quality model, but the objective weighs no expected goals");
    }
  } else {
    f.field("shot_quality", model);
  }
}

template <class Fields, class Race>
void bind_race(Fields& f, Race& race) {
  f.field("level", race.level, base::kRequired);
  f.field("max_blocks", race.max_blocks, base::kRequired);
  f.field("final_candidates", race.final_candidates, base::kRequired);
  f.field("final_blocks", race.final_blocks, base::kRequired);
  f.field("first_seed", race.first_seed, base::kRequired);
}

// {"weight": "ours_attack.shot_chance", "values": [0, 0.5, ...]}
template <class Fields, class Axis>
void bind_sweep_axis(Fields& f, Axis& axis) {
  std::string name;
  if constexpr (!Fields::kReading) name = weight_name(axis.situation, axis.goal);
  f.field("weight", name, base::kRequired);
  if constexpr (Fields::kReading) {
    try {
      std::tie(axis.situation, axis.goal) = parse_weight_name(name, f.path("weight"));
    } catch (const std::invalid_argument& e) {
      f.fail("weight", e.what());
    }
  }
  f.field("values", axis.values, base::kRequired);
}

template <class Fields, class Config>
void bind(Fields& f, Config& c) {
  f.constant("format", std::string(kRunConfigFormat), "must be \"" + std::string(kRunConfigFormat) + "\"");
  int version = kRunConfigVersion;
  f.field("version", version, base::kRequired);
  if constexpr (Fields::kReading) {
    if (version < 1 || version > kRunConfigVersion) {
      f.fail("version", "this teamtune reads run config versions 1 to " + std::to_string(kRunConfigVersion));
    }
  }
  f.field("algorithm", c.algorithm, base::kRequired);
  // stored as null when the algorithm needs none
  std::optional<std::string> local_algorithm;
  if (!c.local_algorithm.empty()) local_algorithm = c.local_algorithm;
  f.field("local_algorithm", local_algorithm, base::kRequired);
  if constexpr (Fields::kReading) c.local_algorithm = local_algorithm.value_or("");
  f.field("seed", c.seed, base::kRequired);
  if (version >= 2) f.field("population", c.population, base::kRequired);
  f.section(
      "parameters",
      [&] {
        bind_names(f, "situations", c.situations, evaluator::situation_name, parse_situations);
        bind_names(f, "goals", c.goals, evaluator::goal_name, parse_goals);
        f.field("lower", c.lower, base::kRequired);
        f.field("upper", c.upper, base::kRequired);
        f.field("initial_step", c.initial_step, base::kRequired);
        f.section("start", [&] { evaluator::bind_fields(f, c.start); }, base::kRequired);
      },
      base::kRequired);
  f.section(
      "objective",
      [&] {
        bind_objective_terms(f, c, version);
        f.field("matches", c.matches, base::kRequired);
        f.items("opponents", c.opponents, [&](auto& team) { agent::bind_fields(f, team); }, base::kRequired);
        f.field("first_seed", c.first_seed, base::kRequired);
        // derived from the three above; RunConfig::from_json checks it
        if constexpr (Fields::kReading) {
          f.raw("seeds", base::kRequired);
        } else {
          f.put("seeds", c.training_seeds());
        }
      },
      base::kRequired);
  f.section(
      "validation",
      [&] {
        f.field("matches", c.validation_matches, base::kRequired);
        f.field("first_seed", c.validation_first_seed, base::kRequired);
      },
      base::kRequired);
  f.section("match_config", [&] { simcore::bind_fields(f, c.match_config); }, base::kRequired);
  if (version >= 2) {
    if constexpr (Fields::kReading) {
      if (f.has("race")) {
        c.race.emplace();
        f.section("race", [&] { bind_race(f, *c.race); });
      } else {
        f.raw("race", base::kRequired);
      }
    } else if (c.race) {
      f.section("race", [&] { bind_race(f, *c.race); });
    } else {
      f.put("race", nullptr);
    }
  }
  // a search's config has no sweep or screen member (so it reads as before they existed)
  if constexpr (Fields::kReading) {
    if (f.has("sweep")) f.items("sweep", c.sweep, [&](auto& axis) { bind_sweep_axis(f, axis); });
    if (f.has("screen")) {
      c.screen.emplace();
      f.section("screen", [&] {
        f.field("trajectories", c.screen->trajectories, base::kRequired);
        f.field("levels", c.screen->levels, base::kRequired);
      });
    }
  } else {
    if (!c.sweep.empty()) f.items("sweep", c.sweep, [&](const auto& axis) { bind_sweep_axis(f, axis); });
    if (c.screen) {
      f.section("screen", [&] {
        f.field("trajectories", c.screen->trajectories);
        f.field("levels", c.screen->levels);
      });
    }
  }
  f.section(
      "stopping",
      [&] {
        f.field("max_evals", c.stopping.max_evals);
        if (version >= 2) f.field("max_matches", c.stopping.max_matches);
        f.field("max_time_seconds", c.stopping.max_time_seconds);
        f.field("stopval", c.stopping.stopval);
        f.field("ftol_rel", c.stopping.ftol_rel);
        f.field("ftol_abs", c.stopping.ftol_abs);
        f.field("xtol_rel", c.stopping.xtol_rel);
        f.field("xtol_abs", c.stopping.xtol_abs);
      },
      base::kRequired);
}

void flatten(const json& value, const std::string& path, std::map<std::string, json>& out) {
  if (value.is_object() && !value.empty()) {
    for (auto it = value.begin(); it != value.end(); ++it) flatten(it.value(), path.empty() ? it.key() : path + "." + it.key(), out);
  } else if (value.is_array() && !value.empty() && std::any_of(value.begin(), value.end(), [](const json& v) { return v.is_structured(); })) {
    for (std::size_t i = 0; i < value.size(); ++i) flatten(value[i], path + "[" + std::to_string(i) + "]", out);
  } else {
    out[path] = value;
  }
}

// A setting as a difference names it: strings unquoted, null as "none".
std::string shown(const json& value) {
  if (value.is_null()) return "none";
  return value.is_string() ? base::shortened(value.get<std::string>()) : base::shown_json(value);
}

}  // namespace

std::vector<agent::TeamSpec> RunConfig::default_opponents() {
  return {agent::parse_team_spec("mrb"), agent::parse_team_spec("chaser")};
}

ParameterSpace RunConfig::space() const { return ParameterSpace(start, situations, goals, lower, upper); }

std::pair<evaluator::TacticalSituation, evaluator::GoalId> parse_weight_name(std::string_view text,
                                                                               std::string_view flag) {
  const std::size_t dot = text.find('.');
  const auto situation = dot == std::string_view::npos ? std::nullopt : evaluator::situation_from_name(text.substr(0, dot));
  const auto goal = dot == std::string_view::npos ? std::nullopt : evaluator::goal_from_name(text.substr(dot + 1));
  if (situation && goal) return {*situation, *goal};
  std::string situations;
  for (int i = 0; i < evaluator::kSituationCount; ++i) {
    situations += (i > 0 ? ", " : "") + std::string(evaluator::situation_name(static_cast<evaluator::TacticalSituation>(i)));
  }
  std::string goals;
  for (int i = 0; i < evaluator::kGoalCount; ++i) {
    goals += (i > 0 ? ", " : "") + std::string(evaluator::goal_name(static_cast<evaluator::GoalId>(i)));
  }
  throw std::invalid_argument(std::string(flag) + " = '" + base::shortened(std::string(text)) +
                              "': not a weight (SITUATION.GOAL; situations: " + situations + "; goals: " + goals + ")");
}

std::string weight_name(evaluator::TacticalSituation situation, evaluator::GoalId goal) {
  return std::string(evaluator::situation_name(situation)) + "." + evaluator::goal_name(goal);
}

SweepAxis parse_sweep_axis(std::string_view text, std::string_view flag) {
  const std::string shown = std::string(flag) + " = '" + base::shortened(std::string(text)) + "'";
  const std::size_t equals = text.find('=');
  if (equals == std::string_view::npos) {
    throw std::invalid_argument(shown + ": must be SITUATION.GOAL=FROM:TO:N, e.g. ours_attack.shot_chance=0:2:9");
  }
  SweepAxis axis;
  std::tie(axis.situation, axis.goal) = parse_weight_name(text.substr(0, equals), flag);
  const std::string range(text.substr(equals + 1));
  double from = 0, to = 0;
  int count = 0;
  char end = 0;
  if (std::sscanf(range.c_str(), "%lf:%lf:%d%c", &from, &to, &count, &end) != 3) {
    throw std::invalid_argument(shown + ": the range must be FROM:TO:N, e.g. 0:2:9");
  }
  if (!(std::isfinite(from) && std::isfinite(to) && from >= 0)) {
    throw std::invalid_argument(shown + ": FROM and TO must be finite weights >= 0");
  }
  if (!(from < to)) throw std::invalid_argument(shown + ": the range is empty (FROM must be below TO)");
  if (count < 2) throw std::invalid_argument(shown + ": N must be at least 2 values");
  if (count > kMaxSweepValues) {
    throw std::invalid_argument(shown + ": N must be at most " + std::to_string(kMaxSweepValues) + " values");
  }
  for (int i = 0; i < count; ++i) {
    axis.values.push_back(i + 1 == count ? to : from + (to - from) * i / (count - 1));
  }
  return axis;
}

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

namespace {

// The seeds one pass of the match plan takes: one per round of 2 x |opponents| matches.
int seeds_per_block(int matches, std::size_t opponents) {
  const int per_seed = 2 * static_cast<int>(std::max<std::size_t>(opponents, 1));
  return (matches + per_seed - 1) / per_seed;
}

std::vector<std::uint64_t> seed_range(std::uint64_t first, int count) {
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < count; ++i) seeds.push_back(first + static_cast<std::uint64_t>(i));
  return seeds;
}

// the seeds first..last of two ranges overlap
bool overlap(std::uint64_t first_a, std::uint64_t last_a, std::uint64_t first_b, std::uint64_t last_b) {
  return first_a <= last_b && first_b <= last_a;
}

}  // namespace

std::vector<std::uint64_t> RunConfig::training_seeds() const { return block_seeds(0); }

std::vector<std::uint64_t> RunConfig::block_seeds(int block) const {
  const int count = seeds_per_block(matches, opponents.size());
  return seed_range(first_seed + static_cast<std::uint64_t>(block) * static_cast<std::uint64_t>(count), count);
}

std::vector<std::uint64_t> RunConfig::final_block_seeds(int block) const {
  const int count = seeds_per_block(matches, opponents.size());
  const std::uint64_t first = race ? race->first_seed : RaceRules{}.first_seed;
  return seed_range(first + static_cast<std::uint64_t>(block) * static_cast<std::uint64_t>(count), count);
}

std::vector<std::uint64_t> RunConfig::validation_seeds(int count) const {
  const int per_seed = 2 * static_cast<int>(std::max<std::size_t>(opponents.size(), 1));
  const int rounds = (count + per_seed - 1) / per_seed;
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < rounds; ++i) seeds.push_back(validation_first_seed + static_cast<std::uint64_t>(i));
  const std::vector<std::uint64_t> training = training_seeds();
  if (!seeds.empty() && !training.empty() && seeds.front() <= training.back() && training.front() <= seeds.back()) {
    throw std::invalid_argument("held-out seeds " + std::to_string(seeds.front()) + ".." + std::to_string(seeds.back()) +
                                " overlap the training seeds " + std::to_string(training.front()) + ".." +
                                std::to_string(training.back()) + " (choose another --validation-first-seed)");
  }
  if (!seeds.empty() && seeds.back() >= kSeedLimit) throw std::invalid_argument("held-out seeds must be below 2^63");
  return seeds;
}

void RunConfig::check() const {
  if (matches < 1) throw base::field_error("", "--matches", std::to_string(matches), "K must be >= 1");
  if (validation_matches < 0) {
    throw base::field_error("", "--validation-matches", std::to_string(validation_matches), "must be >= 0");
  }
  if (opponents.empty()) throw std::invalid_argument("--opponents: the pool needs at least one team");
  if (seed >= kSeedLimit) throw base::field_error("", "--seed", std::to_string(seed), "must be below 2^63");
  if (first_seed >= kSeedLimit - static_cast<std::uint64_t>(matches)) {
    throw base::field_error("", "--first-seed", std::to_string(first_seed), "training seeds must be below 2^63");
  }
  if (!(std::isfinite(initial_step) && initial_step > 0)) {
    throw base::field_error("", "--initial-step", base::exact_text(initial_step), "must be > 0");
  }
  if (stopping.max_evals && *stopping.max_evals < 1) {
    throw base::field_error("", "--max-evals", std::to_string(*stopping.max_evals), "must be >= 1");
  }
  auto positive = [](const std::optional<double>& value, const char* flag) {
    if (value && !(std::isfinite(*value) && *value > 0)) {
      throw base::field_error("", flag, base::exact_text(*value), "must be > 0");
    }
  };
  positive(stopping.max_time_seconds, "--max-time");
  positive(stopping.ftol_rel, "--ftol-rel");
  positive(stopping.ftol_abs, "--ftol-abs");
  positive(stopping.xtol_rel, "--xtol-rel");
  positive(stopping.xtol_abs, "--xtol-abs");
  if (stopping.stopval && !std::isfinite(*stopping.stopval)) throw std::invalid_argument("--stopval: must be finite");
  if (stopping.max_matches && *stopping.max_matches < 1) {
    throw base::field_error("", "--max-matches", std::to_string(*stopping.max_matches), "must be >= 1");
  }
  if (population && *population < 5) {
    throw base::field_error("", "--population", std::to_string(*population), "CMA-ES needs at least 5");
  }
  if (population && algorithm != kCmaesAlgorithm) {
    throw base::field_error("", "--population", std::to_string(*population), "only CMAES has a population");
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
    throw base::field_error("", "--weight", std::to_string(sweep.size()) + " weights", "a sweep varies one or two");
  }
  if (sweep.size() == 2 && sweep[0].situation == sweep[1].situation && sweep[0].goal == sweep[1].goal) {
    throw std::invalid_argument("--weight: " + weight_name(sweep[0].situation, sweep[0].goal) + " is given twice");
  }
  for (const SweepAxis& axis : sweep) {
    const bool values_ok = axis.values.size() >= 2 && std::all_of(axis.values.begin(), axis.values.end(), [](double v) {
                             return std::isfinite(v) && v >= 0;
                           });
    if (!values_ok) {
      throw std::invalid_argument("--weight " + weight_name(axis.situation, axis.goal) +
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
  if (race) throw std::invalid_argument("--race: a " + kind + " plays all of its points, it does not race");
  if (population) throw std::invalid_argument("--population: a " + kind + " has no population");
  if (!stopping.max_evals || *stopping.max_evals != points) {
    throw std::invalid_argument("a " + kind + " of " + std::to_string(points) + " points plays " +
                                std::to_string(points) + " trials (stopping.max_evals)");
  }
  if (stopping.max_matches && points * matches > *stopping.max_matches) {
    throw base::field_error("", "--max-matches", std::to_string(*stopping.max_matches),
                            design + " x " + std::to_string(matches) + " matches need " +
                                std::to_string(points * matches) + " matches: " + smaller +
                                ", fewer --matches or a larger budget");
  }
  if (stopping.max_time_seconds || stopping.stopval || stopping.ftol_rel || stopping.ftol_abs || stopping.xtol_rel ||
      stopping.xtol_abs) {
    throw std::invalid_argument("a " + kind + " plays all of its points: it takes no stopping rule but --max-matches");
  }
}

void RunConfig::check_race() const {
  const int blocks = race ? race->max_blocks : 1;
  const std::vector<std::uint64_t> last_block = block_seeds(blocks - 1);
  if (last_block.back() >= kSeedLimit) throw std::invalid_argument("--race-max-blocks: training seeds must be below 2^63");
  if (validation_matches > 0 && overlap(first_seed, last_block.back(), validation_first_seed,
                                        validation_first_seed + static_cast<std::uint64_t>(validation_matches))) {
    throw base::field_error("", "--validation-first-seed", std::to_string(validation_first_seed),
                            "the held-out seeds must not meet the training blocks' seeds " + std::to_string(first_seed) +
                                ".." + std::to_string(last_block.back()));
  }
  if (!race) return;
  const RaceRules& rules = *race;
  if (!(rules.level > 0 && rules.level <= 0.5)) {
    throw base::field_error("", "--race", base::exact_text(rules.level), "the level must be in (0, 0.5]");
  }
  if (rules.max_blocks < 1) throw base::field_error("", "--race-max-blocks", std::to_string(rules.max_blocks), "must be >= 1");
  if (rules.final_candidates < 1) {
    throw base::field_error("", "--final-candidates", std::to_string(rules.final_candidates), "must be >= 1");
  }
  if (rules.final_blocks < 1) throw base::field_error("", "--final-blocks", std::to_string(rules.final_blocks), "must be >= 1");
  const std::uint64_t final_last = final_block_seeds(rules.final_blocks - 1).back();
  if (final_last >= kSeedLimit) throw std::invalid_argument("--final-first-seed: final race seeds must be below 2^63");
  if (overlap(rules.first_seed, final_last, first_seed, last_block.back())) {
    throw base::field_error("", "--final-first-seed", std::to_string(rules.first_seed),
                            "the final race's seeds must not meet the training blocks' seeds");
  }
  if (validation_matches > 0 && overlap(rules.first_seed, final_last, validation_first_seed,
                                        validation_first_seed + static_cast<std::uint64_t>(validation_matches))) {
    throw base::field_error("", "--final-first-seed", std::to_string(rules.first_seed),
                            "the final race's seeds must not meet the held-out seeds");
  }
}

json RunConfig::to_json() const {
  base::JsonWriter writer;
  bind(writer, *this);
  return std::move(writer).document();
}

RunConfig RunConfig::from_json(const json& document, const std::string& source) {
  RunConfig config;
  base::JsonReader reader(document, source);
  bind(reader, config);
  reader.finish();
  config.match_config.check(source, "match_config.");
  if (document["objective"]["seeds"] != json(config.training_seeds())) {
    throw base::field_error(source, "objective.seeds", base::shown_json(document["objective"]["seeds"]),
                            "do not follow from first_seed, matches and opponents");
  }
  return config;
}

std::vector<std::string> config_differences(const json& stored, const json& given, std::size_t limit) {
  std::map<std::string, json> a;
  std::map<std::string, json> b;
  flatten(stored, "", a);
  flatten(given, "", b);
  std::set<std::string> keys;
  for (const auto& [key, value] : a) keys.insert(key);
  for (const auto& [key, value] : b) keys.insert(key);
  std::vector<std::string> differences;
  std::size_t count = 0;
  for (const std::string& key : keys) {
    const auto x = a.find(key);
    const auto y = b.find(key);
    const json none;
    const json& stored_value = x == a.end() ? none : x->second;
    const json& given_value = y == b.end() ? none : y->second;
    if (stored_value == given_value) continue;
    if (++count <= limit) differences.push_back(key + ": stored " + shown(stored_value) + ", given " + shown(given_value));
  }
  if (count > limit) differences.push_back("and " + std::to_string(count - limit) + " more");
  return differences;
}

std::vector<MatchSlot> match_plan(const std::vector<std::uint64_t>& seeds, int opponents, int matches) {
  std::vector<MatchSlot> plan;
  const int per_seed = 2 * opponents;
  for (int i = 0; i < matches; ++i) {
    const auto round = static_cast<std::size_t>(i / per_seed);
    if (round >= seeds.size()) throw std::invalid_argument("match plan: not enough seeds for " + std::to_string(matches) + " matches");
    plan.push_back({seeds[round], (i / 2) % opponents, i % 2 == 0 ? db::Side::kLeft : db::Side::kRight});
  }
  return plan;
}

RunConfig stored_run_config(const db::Reader& reader, std::int64_t run_id) {
  const auto detail = reader.run_detail(run_id);
  const std::string source = reader.file().string() + ": run " + std::to_string(run_id) + " config";
  if (!detail) throw std::invalid_argument(reader.file().string() + ": no run with id " + std::to_string(run_id));
  return RunConfig::from_json(base::parse_json_text(detail->config_json, source), source);
}

evaluator::Weights weights_of(const std::vector<db::TrialParam>& params, const RunConfig& config,
                              const std::string& source) {
  evaluator::Weights weights;
  weights.set_settings(config.start.settings());
  std::vector<bool> seen(evaluator::kSituationCount * evaluator::kGoalCount, false);
  for (const db::TrialParam& param : params) {
    const auto situation = evaluator::situation_from_name(param.situation);
    const auto goal = evaluator::goal_from_name(param.goal);
    if (!situation || !goal) {
      throw std::invalid_argument(source + ": weight " + param.situation + "." + param.goal + ": unknown to this teamtune");
    }
    weights.set(*situation, *goal, param.value);
    seen[static_cast<int>(*situation) * evaluator::kGoalCount + static_cast<int>(*goal)] = true;
  }
  for (int s = 0; s < evaluator::kSituationCount; ++s) {
    for (int g = 0; g < evaluator::kGoalCount; ++g) {
      if (!seen[s * evaluator::kGoalCount + g]) {
        throw std::invalid_argument(source + ": weight " +
                                    evaluator::situation_name(static_cast<evaluator::TacticalSituation>(s)) + "." +
                                    evaluator::goal_name(static_cast<evaluator::GoalId>(g)) + " is not stored");
      }
    }
  }
  return weights;
}

std::vector<db::TrialParam> trial_params(const evaluator::Weights& weights) {
  std::vector<db::TrialParam> params;
  for (int s = 0; s < evaluator::kSituationCount; ++s) {
    for (int g = 0; g < evaluator::kGoalCount; ++g) {
      const auto situation = static_cast<evaluator::TacticalSituation>(s);
      const auto goal = static_cast<evaluator::GoalId>(g);
      params.push_back({evaluator::situation_name(situation), evaluator::goal_name(goal), weights.get(situation, goal)});
    }
  }
  return params;
}

}  // namespace teamtune::tuner
