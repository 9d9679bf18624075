#include "tuner/stored_run.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "base/field_error.h"
#include "base/files.h"
#include "base/text.h"

namespace teamtune::tuner {

using nlohmann::json;

namespace {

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
