#include "tuner/run_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>

#include "tuner/text.h"

namespace teamtune::tuner {

using nlohmann::json;

namespace {

constexpr std::uint64_t kSeedLimit = std::uint64_t{1} << 63;

json optional_json(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }
json optional_json(const std::optional<int>& value) { return value ? json(*value) : json(nullptr); }

// A strict reader of one object: every key must be known, and is read at most once.
class ObjectReader {
 public:
  ObjectReader(const json& object, std::string source, std::string prefix)
      : object_(object), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!object_.is_object()) fail("", "must be a JSON object");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw std::invalid_argument(source_ + ": " + (prefix_.empty() ? key : key.empty() ? prefix_ : prefix_ + "." + key) +
                                ": " + reason);
  }
  const json& get(const std::string& key) {
    seen_.insert(key);
    if (!object_.contains(key)) fail(key, "missing");
    return object_[key];
  }
  bool has(const std::string& key) const { return object_.contains(key) && !object_[key].is_null(); }
  template <typename T>
  T number(const std::string& key) {
    const json& value = get(key);
    if (!value.is_number()) fail(key, "must be a number");
    if constexpr (std::is_integral_v<T>) {
      if (!value.is_number_integer()) fail(key, "must be an integer");
      if constexpr (std::is_unsigned_v<T>) {
        if (value.is_number_integer() && !value.is_number_unsigned() && value.get<std::int64_t>() < 0) {
          fail(key, "must be >= 0");
        }
      }
    }
    return value.get<T>();
  }
  template <typename T>
  std::optional<T> optional_number(const std::string& key) {
    seen_.insert(key);
    if (!has(key)) return std::nullopt;
    return number<T>(key);
  }
  std::string text(const std::string& key) {
    const json& value = get(key);
    if (!value.is_string()) fail(key, "must be a string");
    return value.get<std::string>();
  }
  void finish() const {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      if (!seen_.contains(it.key())) fail(it.key(), "unknown key");
    }
  }

 private:
  const json& object_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> seen_;
};

std::vector<std::string> names_of(const json& array, ObjectReader& reader, const std::string& key) {
  if (!array.is_array()) reader.fail(key, "must be an array of names");
  std::vector<std::string> names;
  for (const json& name : array) {
    if (!name.is_string()) reader.fail(key, "must be an array of names");
    names.push_back(name.get<std::string>());
  }
  return names;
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

std::string shown(const json& value) {
  if (value.is_null()) return "none";
  std::string text = value.is_string() ? value.get<std::string>() : value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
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

void RunConfig::validate() const {
  if (matches < 1) throw std::invalid_argument("--matches = " + std::to_string(matches) + ": K must be >= 1");
  if (validation_matches < 0) {
    throw std::invalid_argument("--validation-matches = " + std::to_string(validation_matches) + ": must be >= 0");
  }
  if (opponents.empty()) throw std::invalid_argument("--opponents: the pool needs at least one team");
  if (seed >= kSeedLimit) throw std::invalid_argument("--seed = " + std::to_string(seed) + ": must be below 2^63");
  if (first_seed >= kSeedLimit - static_cast<std::uint64_t>(matches)) {
    throw std::invalid_argument("--first-seed = " + std::to_string(first_seed) + ": training seeds must be below 2^63");
  }
  if (!(std::isfinite(initial_step) && initial_step > 0)) {
    throw std::invalid_argument("--initial-step = " + exact_text(initial_step) + ": must be > 0");
  }
  if (stopping.max_evals && *stopping.max_evals < 1) {
    throw std::invalid_argument("--max-evals = " + std::to_string(*stopping.max_evals) + ": must be >= 1");
  }
  auto positive = [](const std::optional<double>& value, const char* flag) {
    if (value && !(std::isfinite(*value) && *value > 0)) {
      throw std::invalid_argument(std::string(flag) + " = " + exact_text(*value) + ": must be > 0");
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
  json situation_names = json::array();
  for (const auto s : situations) situation_names.push_back(evaluator::situation_name(s));
  json goal_names = json::array();
  for (const auto g : goals) goal_names.push_back(evaluator::goal_name(g));
  json pool = json::array();
  for (const agent::TeamSpec& team : opponents) pool.push_back(team_to_json(team));
  return {{"format", "teamtune-run-config"},
          {"version", kRunConfigVersion},
          {"algorithm", algorithm},
          {"local_algorithm", local_algorithm.empty() ? json(nullptr) : json(local_algorithm)},
          {"seed", seed},
          {"parameters",
           {{"situations", situation_names},
            {"goals", goal_names},
            {"lower", lower},
            {"upper", upper},
            {"initial_step", initial_step},
            {"start", start.to_json()}}},
          {"objective",
           {{"definition", kObjectiveDefinition},
            {"matches", matches},
            {"opponents", pool},
            {"first_seed", first_seed},
            {"seeds", training_seeds()}}},
          {"validation", {{"matches", validation_matches}, {"first_seed", validation_first_seed}}},
          {"match_config", match_config.to_json()},
          {"stopping",
           {{"max_evals", optional_json(stopping.max_evals)},
            {"max_time_seconds", optional_json(stopping.max_time_seconds)},
            {"stopval", optional_json(stopping.stopval)},
            {"ftol_rel", optional_json(stopping.ftol_rel)},
            {"ftol_abs", optional_json(stopping.ftol_abs)},
            {"xtol_rel", optional_json(stopping.xtol_rel)},
            {"xtol_abs", optional_json(stopping.xtol_abs)}}}};
}

RunConfig RunConfig::from_json(const json& document, const std::string& source) {
  RunConfig config;
  ObjectReader top(document, source, "");
  if (top.text("format") != "teamtune-run-config") top.fail("format", "must be \"teamtune-run-config\"");
  if (top.number<int>("version") != kRunConfigVersion) {
    top.fail("version", "this teamtune reads run config version " + std::to_string(kRunConfigVersion));
  }
  config.algorithm = top.text("algorithm");
  top.get("local_algorithm");
  config.local_algorithm = top.has("local_algorithm") ? top.text("local_algorithm") : "";
  config.seed = top.number<std::uint64_t>("seed");

  ObjectReader parameters(top.get("parameters"), source, "parameters");
  config.situations = parse_situations(names_of(parameters.get("situations"), parameters, "situations"),
                                       source + ": parameters.situations");
  config.goals = parse_goals(names_of(parameters.get("goals"), parameters, "goals"), source + ": parameters.goals");
  config.lower = parameters.number<double>("lower");
  config.upper = parameters.number<double>("upper");
  config.initial_step = parameters.number<double>("initial_step");
  config.start = evaluator::Weights::from_json(parameters.get("start"), source + ": parameters.start");
  parameters.finish();

  ObjectReader objective(top.get("objective"), source, "objective");
  if (objective.text("definition") != kObjectiveDefinition) {
    objective.fail("definition", "another objective than this teamtune's (" + std::string(kObjectiveDefinition) + ")");
  }
  config.matches = objective.number<int>("matches");
  const json& pool = objective.get("opponents");
  if (!pool.is_array()) objective.fail("opponents", "must be an array of teams");
  config.opponents.clear();
  for (std::size_t i = 0; i < pool.size(); ++i) {
    config.opponents.push_back(team_from_json(pool[i], source + ": objective.opponents[" + std::to_string(i) + "]"));
  }
  config.first_seed = objective.number<std::uint64_t>("first_seed");
  objective.get("seeds");
  objective.finish();

  ObjectReader validation(top.get("validation"), source, "validation");
  config.validation_matches = validation.number<int>("matches");
  config.validation_first_seed = validation.number<std::uint64_t>("first_seed");
  validation.finish();

  config.match_config = simcore::MatchConfig::from_json(top.get("match_config"), source + ": match_config");

  ObjectReader stopping(top.get("stopping"), source, "stopping");
  config.stopping.max_evals = stopping.optional_number<int>("max_evals");
  config.stopping.max_time_seconds = stopping.optional_number<double>("max_time_seconds");
  config.stopping.stopval = stopping.optional_number<double>("stopval");
  config.stopping.ftol_rel = stopping.optional_number<double>("ftol_rel");
  config.stopping.ftol_abs = stopping.optional_number<double>("ftol_abs");
  config.stopping.xtol_rel = stopping.optional_number<double>("xtol_rel");
  config.stopping.xtol_abs = stopping.optional_number<double>("xtol_abs");
  stopping.finish();
  top.finish();
  if (document["objective"]["seeds"] != json(config.training_seeds())) {
    throw std::invalid_argument(source + ": objective.seeds: do not follow from first_seed, matches and opponents");
  }
  return config;
}

json team_to_json(const agent::TeamSpec& team) {
  if (!team.decision_layer) return {{"name", team.name}};
  return {{"name", team.name}, {"weights", team.weights.to_json()}};
}

agent::TeamSpec team_from_json(const json& document, const std::string& source) {
  ObjectReader reader(document, source, "");
  agent::TeamSpec team;
  team.name = reader.text("name");
  if (reader.has("weights")) {
    team.decision_layer = true;
    team.weights = evaluator::Weights::from_json(reader.get("weights"), source + ": weights");
  } else {
    const auto& builtin = agent::builtin_team_names();
    if (std::find(builtin.begin(), builtin.end(), team.name) == builtin.end() || team.name == "mrb") {
      reader.fail("name", "'" + team.name + "' is not a built-in team without weights");
    }
    team.weights = evaluator::Weights::defaults();
  }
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
