#include "evaluator/weights.h"

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "base/files.h"
#include "base/json_fields.h"

namespace teamtune::evaluator {

// evaluator/data/default_weights.json, embedded by CMake (default_weights_data.cpp)
extern const char* const kDefaultWeightsJson;

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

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

// Every situation needs every goal's weight, each a finite number >= 0.
template <class Fields, class Matrix, class Settings>
void bind(Fields& f, Matrix& values, Settings& settings) {
  f.constant("format", std::string(kWeightsFormat), "must be \"" + std::string(kWeightsFormat) + "\"");
  f.constant("version", kWeightsVersion, "this teamtune reads weights version " + std::to_string(kWeightsVersion));
  f.field("expected_utility", settings.expected_utility);
  static const std::string unknown_situation = "unknown situation (expected one of: " + list_situations() + ")";
  static const std::string unknown_goal = "unknown goal function (expected one of: " + list_goals() + ")";
  f.section(
      "weights",
      [&] {
        for (int s = 0; s < kSituationCount; ++s) {
          f.section(
              situation_name(static_cast<TacticalSituation>(s)),
              [&] {
                for (int g = 0; g < kGoalCount; ++g) {
                  f.field(goal_name(static_cast<GoalId>(g)), values[s][g], base::Bounds{0, kInfinity}, base::kRequired);
                }
              },
              base::kRequired, unknown_goal);
        }
      },
      base::kRequired, unknown_situation);
}

}  // namespace

void bind_fields(base::JsonReader& fields, Weights& weights) { bind(fields, weights.values_, weights.settings_); }
void bind_fields(base::JsonWriter& fields, const Weights& weights) { bind(fields, weights.values_, weights.settings_); }

const Weights& Weights::defaults() {
  static const Weights weights = from_json(nlohmann::json::parse(kDefaultWeightsJson), "evaluator/data/default_weights.json");
  return weights;
}

Weights Weights::from_json(const nlohmann::json& document, const std::string& source) {
  return base::read_document<Weights>(document, source, Weights{},
                                      "unknown key (expected format, version, weights, expected_utility)");
}

Weights Weights::from_file(const std::string& path) {
  return from_json(base::read_json_file(path, "the weights file"), path);
}

nlohmann::json Weights::to_json() const {
  return base::write_document(*this);
}

}  // namespace teamtune::evaluator
