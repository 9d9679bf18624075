#include "tuner/run_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

#include "base/field_error.h"
#include "base/json_fields.h"
#include "base/text.h"

namespace teamtune::tuner {

using nlohmann::json;

namespace {

constexpr std::uint64_t kSeedLimit = std::uint64_t{1} << 63;

// A team: {"name": ...} for a built-in one, {"name": ..., "weights": {...}} for a
// decision-layer team (the weights in full).
template <class Fields, class Team>
void bind_team(Fields& f, Team& team) {
  f.field("name", team.name, base::kRequired);
  if constexpr (Fields::kReading) {
    team.decision_layer = f.has("weights");
    if (team.decision_layer) {
      f.section("weights", [&] { evaluator::bind_fields(f, team.weights); });
    } else {
      f.raw("weights");
      const auto& builtin = agent::builtin_team_names();
      if (std::find(builtin.begin(), builtin.end(), team.name) == builtin.end() || team.name == "mrb") {
        f.fail("name", "'" + team.name + "' is not a built-in team without weights");
      }
      team.weights = evaluator::Weights::defaults();
    }
  } else if (team.decision_layer) {
    f.section("weights", [&] { evaluator::bind_fields(f, team.weights); });
  }
}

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

template <class Fields, class Config>
void bind(Fields& f, Config& c) {
  f.constant("format", std::string(kRunConfigFormat), "must be \"" + std::string(kRunConfigFormat) + "\"");
  f.constant("version", kRunConfigVersion, "this teamtune reads run config version " + std::to_string(kRunConfigVersion));
  f.field("algorithm", c.algorithm, base::kRequired);
  // stored as null when the algorithm needs none
  std::optional<std::string> local_algorithm;
  if (!c.local_algorithm.empty()) local_algorithm = c.local_algorithm;
  f.field("local_algorithm", local_algorithm, base::kRequired);
  if constexpr (Fields::kReading) c.local_algorithm = local_algorithm.value_or("");
  f.field("seed", c.seed, base::kRequired);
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
        f.constant("definition", std::string(kObjectiveDefinition),
                   "another objective than this teamtune's (" + std::string(kObjectiveDefinition) + ")");
        f.field("matches", c.matches, base::kRequired);
        f.items("opponents", c.opponents, [&](auto& team) { bind_team(f, team); }, base::kRequired);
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
  f.section(
      "stopping",
      [&] {
        f.field("max_evals", c.stopping.max_evals);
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

std::vector<std::uint64_t> RunConfig::training_seeds() const {
  const int per_seed = 2 * static_cast<int>(std::max<std::size_t>(opponents.size(), 1));
  const int count = (matches + per_seed - 1) / per_seed;
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < count; ++i) seeds.push_back(first_seed + static_cast<std::uint64_t>(i));
  return seeds;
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
  (void)space();
  (void)validation_seeds(validation_matches);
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

json team_to_json(const agent::TeamSpec& team) {
  base::JsonWriter writer;
  bind_team(writer, team);
  return std::move(writer).document();
}

agent::TeamSpec team_from_json(const json& document, const std::string& source) {
  agent::TeamSpec team;
  base::JsonReader reader(document, source);
  bind_team(reader, team);
  reader.finish();
  return team;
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
