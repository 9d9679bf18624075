#include "evaluator/weights.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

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

// The key path (e.g. weights.ours_defence.possession) at `end` in JSON text: so that a
// value JSON cannot hold, like NaN, is reported by its key rather than a byte offset.
std::string key_path_at(const std::string& text, std::size_t end) {
  std::vector<std::string> objects;  // keys of the enclosing objects
  std::string key;                   // the last key seen in the innermost object
  std::string string;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t i = 0; i < std::min(end, text.size()); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      } else {
        string += c;
      }
      continue;
    }
    if (c == '"') {
      in_string = true;
      string.clear();
    } else if (c == ':') {
      key = string;
    } else if (c == '{') {
      objects.push_back(key);
      key.clear();
    } else if (c == '}') {
      if (!objects.empty()) objects.pop_back();
      key.clear();
    } else if (c == ',') {
      key.clear();
    }
  }
  std::string path;
  for (const std::string& k : objects) {
    if (!k.empty()) path += (path.empty() ? "" : ".") + k;
  }
  if (!key.empty()) path += (path.empty() ? "" : ".") + key;
  return path;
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
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const std::string key = key_path_at(text, e.byte);
    throw std::invalid_argument(path + ": " + (key.empty() ? "" : key + ": ") + "not valid JSON (byte " +
                                std::to_string(e.byte) + "; numbers must be finite, JSON has no NaN or Infinity)");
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
