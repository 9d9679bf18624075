#include "evaluator/weights.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace teamtune::evaluator {

// evaluator/data/default_weights.json, embedded by CMake (default_weights_data.cpp)
extern const char* const kDefaultWeightsJson;

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& reason) {
  throw std::invalid_argument(source + ": " + key + ": " + reason);
}

std::string list_situations() {
  std::string names;
  for (int s = 0; s < kSituationCount; ++s) names += (s ? ", " : "") + std::string(situation_name(static_cast<TacticalSituation>(s)));
  return names;
}

std::string list_goals() {
  std::string names;
  for (int g = 0; g < kGoalCount; ++g) names += (g ? ", " : "") + std::string(goal_name(static_cast<GoalId>(g)));
  return names;
}

}  // namespace

const Weights& Weights::defaults() {
  static const Weights weights = from_json(nlohmann::json::parse(kDefaultWeightsJson), "evaluator/data/default_weights.json");
  return weights;
}

Weights Weights::from_json(const nlohmann::json& document, const std::string& source) {
  if (!document.is_object()) fail(source, "(document)", "must be a JSON object");
  for (auto it = document.begin(); it != document.end(); ++it) {
    if (it.key() != "format" && it.key() != "version" && it.key() != "weights" && it.key() != "expected_utility") {
      fail(source, it.key(), "unknown key (expected format, version, weights, expected_utility)");
    }
  }
  if (!document.contains("format") || document["format"] != "teamtune-weights") {
    fail(source, "format", "must be \"teamtune-weights\"");
  }
  if (!document.contains("version") || !document["version"].is_number_integer()) fail(source, "version", "missing");
  if (document["version"] != kWeightsVersion) {
    fail(source, "version = " + document["version"].dump(),
         "this teamtune reads weights version " + std::to_string(kWeightsVersion));
  }
  Weights w;
  if (document.contains("expected_utility")) {
    if (!document["expected_utility"].is_boolean()) fail(source, "expected_utility", "must be true or false");
    w.settings_.expected_utility = document["expected_utility"].get<bool>();
  }
  if (!document.contains("weights") || !document["weights"].is_object()) fail(source, "weights", "missing (an object of situations)");
  const nlohmann::json& table = document["weights"];
  for (auto it = table.begin(); it != table.end(); ++it) {
    if (!situation_from_name(it.key())) {
      fail(source, "weights." + it.key(), "unknown situation (expected one of: " + list_situations() + ")");
    }
    if (!it.value().is_object()) fail(source, "weights." + it.key(), "must be an object of goal weights");
    for (auto g = it.value().begin(); g != it.value().end(); ++g) {
      if (!goal_from_name(g.key())) {
        fail(source, "weights." + it.key() + "." + g.key(), "unknown goal function (expected one of: " + list_goals() + ")");
      }
    }
  }
  for (int s = 0; s < kSituationCount; ++s) {
    const std::string situation = situation_name(static_cast<TacticalSituation>(s));
    if (!table.contains(situation)) fail(source, "weights." + situation, "missing (every situation needs its weights)");
    for (int g = 0; g < kGoalCount; ++g) {
      const std::string goal = goal_name(static_cast<GoalId>(g));
      const std::string key = "weights." + situation + "." + goal;
      if (!table[situation].contains(goal)) fail(source, key, "missing (every situation needs every goal function)");
      const nlohmann::json& v = table[situation][goal];
      if (!v.is_number()) fail(source, key + " = " + v.dump(), "must be a number");
      const double value = v.get<double>();
      if (!std::isfinite(value) || value < 0) fail(source, key + " = " + v.dump(), "must be a finite number >= 0");
      w.values_[s][g] = value;
    }
  }
  return w;
}

Weights Weights::from_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the weights file");
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(path + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
  return from_json(document, path);
}

nlohmann::json Weights::to_json() const {
  nlohmann::json table = nlohmann::json::object();
  for (int s = 0; s < kSituationCount; ++s) {
    nlohmann::json row = nlohmann::json::object();
    for (int g = 0; g < kGoalCount; ++g) row[goal_name(static_cast<GoalId>(g))] = values_[s][g];
    table[situation_name(static_cast<TacticalSituation>(s))] = row;
  }
  return {{"format", "teamtune-weights"},
          {"version", kWeightsVersion},
          {"expected_utility", settings_.expected_utility},
          {"weights", table}};
}

}  // namespace teamtune::evaluator
