// The shot-quality model (docs/TUNING.md, "Expected goals"): the probability that a shot
// attempt scores, from what it looked like as the ball was kicked — its distance and the
// goal mouth's angle, the opponent goalie's distance from the line of the kick, the
// opponents in that line, whether the line was within the posts, and the kick's
// elevation. A logistic regression, fitted on simulated shots (`teamtune shots fit`);
// the fitted coefficients are compiled in (measure/data/shot_quality.json). The
// expected goals of a team in a match is the sum over its shot attempts.
#pragma once

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "simcore/match_state.h"

namespace teamtune::base {
class JsonReader;
class JsonWriter;
}  // namespace teamtune::base

namespace teamtune::measure {

inline constexpr int kShotFeatureCount = 7;
using ShotFeatures = std::array<double, kShotFeatureCount>;

// The model's inputs, in the order of shot_feature_names(): 1, log(distance / m),
// angle / rad, min(goalie gap, 10 m) / m, blockers, on target (0 or 1), elevation / 50 deg.
ShotFeatures shot_features(const simcore::ShotAttempt& shot);
const std::array<const char*, kShotFeatureCount>& shot_feature_names();

struct ShotQualityModel {
  ShotFeatures coefficients{};
  int shots = 0;   // the shots it was fitted on
  int goals = 0;   // ... of which goals
  std::string fitted_on;  // how: the command, teams, matches and seeds

  // The compiled-in model.
  static const ShotQualityModel& standard();
  static ShotQualityModel from_json(const nlohmann::json& document, const std::string& source);
  static ShotQualityModel from_file(const std::string& path);
  nlohmann::json to_json() const;

  double probability(const simcore::ShotAttempt& shot) const;
  // The hash of its coefficients: stored with a run whose objective uses expected goals,
  // so that a run is never resumed with another model.
  std::string identity() const;
};

void bind_fields(base::JsonReader& fields, ShotQualityModel& model);
void bind_fields(base::JsonWriter& fields, const ShotQualityModel& model);

// Logistic regression by iteratively reweighted least squares, with a small ridge
// (`ridge` times the identity, the intercept aside) that keeps separable data finite.
// @throws std::invalid_argument without shots, or without both goals and misses.
ShotFeatures fit_logistic(const std::vector<ShotFeatures>& features, const std::vector<int>& goals, double ridge = 1e-3);

// One row of a calibration table: the shots whose predicted probability falls into one
// decile of all predictions, their mean prediction and their share of goals.
struct CalibrationBin {
  int shots = 0;
  double predicted = 0;  // mean predicted probability
  double actual = 0;     // share that scored
  double low = 0;        // the bin's smallest and largest prediction
  double high = 0;
};
std::vector<CalibrationBin> calibration(const std::vector<double>& predicted, const std::vector<int>& goals,
                                        int bins = 10);

// The shot attempts of a match's statistics (MatchResult::to_json()["stats"]["attempts"]),
// as far as the model needs them. @throws std::invalid_argument naming `source`.
std::vector<simcore::ShotAttempt> shot_attempts_from_stats(const nlohmann::json& stats, const std::string& source);

// Writes each team's expected goals into the tally (TeamTally::expected_goals).
void add_expected_goals(simcore::Tally& tally, const ShotQualityModel& model = ShotQualityModel::standard());

}  // namespace teamtune::measure
