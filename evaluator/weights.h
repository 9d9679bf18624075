// The weights w_{i, s^T} of equation (1): one per tactical situation and goal function,
// read from a versioned JSON file keyed by names (docs/FILE-FORMATS.md).
#pragma once

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "evaluator/goal_functions.h"
#include "evaluator/situation.h"

namespace teamtune::base {
class JsonReader;
class JsonWriter;
}  // namespace teamtune::base

namespace teamtune::evaluator {

inline constexpr const char* kWeightsFormat = "teamtune-weights";
inline constexpr int kWeightsVersion = 1;

struct Settings {
  // the footnote's extension: utility as an expectation over success and failure
  bool expected_utility = false;
  bool operator==(const Settings& other) const = default;
};

class Weights {
 public:
  using Matrix = std::array<std::array<double, kGoalCount>, kSituationCount>;

  // evaluator/data/default_weights.json, compiled in: the team `mrb`
  static const Weights& defaults();
  // Every situation needs every goal; names unknown, values negative or not finite,
  // a missing entry or another version are errors naming `source` and the key.
  static Weights from_json(const nlohmann::json& document, const std::string& source);
  static Weights from_file(const std::string& path);
  nlohmann::json to_json() const;

  double get(TacticalSituation s, GoalId g) const { return values_[static_cast<int>(s)][static_cast<int>(g)]; }
  void set(TacticalSituation s, GoalId g, double w) { values_[static_cast<int>(s)][static_cast<int>(g)] = w; }
  const Matrix& values() const { return values_; }
  const Settings& settings() const { return settings_; }
  void set_settings(const Settings& settings) { settings_ = settings; }
  bool operator==(const Weights& other) const = default;

 private:
  friend void bind_fields(base::JsonReader& fields, Weights& weights);
  friend void bind_fields(base::JsonWriter& fields, const Weights& weights);

  Matrix values_{};
  Settings settings_;
};

// The weights file's members for base/json_fields.h: one list reads and writes it, also
// where weights are part of another document (a run config, a team).
void bind_fields(base::JsonReader& fields, Weights& weights);
void bind_fields(base::JsonWriter& fields, const Weights& weights);

}  // namespace teamtune::evaluator
