#include "measure/shot_quality.h"

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

#include "base/files.h"
#include "base/json_fields.h"
#include "base/random.h"
#include "base/text.h"

namespace teamtune::measure {

// measure/data/shot_quality.json, embedded by CMake (shot_quality_data.cpp)
extern const char* const kShotQualityJson;

namespace {

constexpr double kOpenGap = 10.0;  // m: a goalie this far from the line is as good as none

double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

template <class Fields, class Model>
void bind_model(Fields& f, Model& m) {
  f.constant("format", std::string("teamtune-shot-quality"), "must be \"teamtune-shot-quality\"");
  f.constant("version", 1, "this teamtune reads shot-quality version 1");
  std::vector<std::string> names(shot_feature_names().begin(), shot_feature_names().end());
  f.field("features", names, base::kRequired);
  if constexpr (Fields::kReading) {
    if (names != std::vector<std::string>(shot_feature_names().begin(), shot_feature_names().end())) {
      f.fail("features", "must be this teamtune's features, in its order");
    }
  }
  f.field("coefficients", m.coefficients, base::kRequired);
  f.field("shots", m.shots, base::Bounds{0, 1e9});
  f.field("goals", m.goals, base::Bounds{0, 1e9});
  f.field("fitted_on", m.fitted_on);
}

}  // namespace

void bind_fields(base::JsonReader& fields, ShotQualityModel& model) { bind_model(fields, model); }
void bind_fields(base::JsonWriter& fields, const ShotQualityModel& model) { bind_model(fields, model); }

const std::array<const char*, kShotFeatureCount>& shot_feature_names() {
  static const std::array<const char*, kShotFeatureCount> kNames{
      "intercept", "log_distance", "angle", "goalie_gap", "blockers", "on_target", "elevation"};
  return kNames;
}

ShotFeatures shot_features(const simcore::ShotAttempt& shot) {
  return {1.0,
          std::log(std::max(shot.distance, 0.1)),
          shot.angle,
          std::min(shot.goalie_gap, kOpenGap),
          static_cast<double>(shot.blockers),
          shot.on_target ? 1.0 : 0.0,
          shot.elevation / 50.0};
}

const ShotQualityModel& ShotQualityModel::standard() {
  static const ShotQualityModel model =
      from_json(nlohmann::json::parse(kShotQualityJson), "measure/data/shot_quality.json");
  return model;
}

ShotQualityModel ShotQualityModel::from_json(const nlohmann::json& document, const std::string& source) {
  return base::read_document<ShotQualityModel>(document, source);
}

ShotQualityModel ShotQualityModel::from_file(const std::string& path) {
  return from_json(base::read_json_file(path, "the shot-quality model"), path);
}

nlohmann::json ShotQualityModel::to_json() const { return base::write_document(*this); }

double ShotQualityModel::probability(const simcore::ShotAttempt& shot) const {
  const ShotFeatures x = shot_features(shot);
  double z = 0;
  for (int i = 0; i < kShotFeatureCount; ++i) z += coefficients[static_cast<std::size_t>(i)] * x[static_cast<std::size_t>(i)];
  return sigmoid(z);
}

std::string ShotQualityModel::identity() const {
  std::uint64_t hash = 0;
  for (const double c : coefficients) hash = base::mix64(hash ^ std::bit_cast<std::uint64_t>(c));
  return base::hash_hex(hash);
}

ShotFeatures fit_logistic(const std::vector<ShotFeatures>& features, const std::vector<int>& goals, double ridge) {
  const auto n = static_cast<Eigen::Index>(features.size());
  if (n == 0 || features.size() != goals.size()) throw std::invalid_argument("shot-quality fit: no shots");
  const int scored = std::accumulate(goals.begin(), goals.end(), 0);
  if (scored == 0 || scored == static_cast<int>(n)) {
    throw std::invalid_argument("shot-quality fit: " + std::to_string(n) + " shots, " + std::to_string(scored) +
                                " goals: the fit needs both goals and misses");
  }
  Eigen::MatrixXd x(n, kShotFeatureCount);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (int j = 0; j < kShotFeatureCount; ++j) x(i, j) = features[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    y(i) = goals[static_cast<std::size_t>(i)];
  }
  Eigen::VectorXd penalty = Eigen::VectorXd::Constant(kShotFeatureCount, ridge);
  penalty(0) = 0;  // the intercept is not shrunk
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(kShotFeatureCount);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const Eigen::VectorXd p = (x * beta).unaryExpr([](double z) { return sigmoid(z); });
    const Eigen::VectorXd w = p.array() * (1.0 - p.array());
    Eigen::MatrixXd hessian = x.transpose() * w.asDiagonal() * x;
    hessian.diagonal() += penalty;
    const Eigen::VectorXd gradient = x.transpose() * (y - p) - penalty.cwiseProduct(beta);
    const Eigen::VectorXd step = hessian.ldlt().solve(gradient);
    beta += step;
    if (step.lpNorm<Eigen::Infinity>() < 1e-10) break;
  }
  ShotFeatures out{};
  for (int j = 0; j < kShotFeatureCount; ++j) out[static_cast<std::size_t>(j)] = beta(j);
  return out;
}

std::vector<CalibrationBin> calibration(const std::vector<double>& predicted, const std::vector<int>& goals, int bins) {
  if (predicted.size() != goals.size() || bins < 1) throw std::invalid_argument("calibration: mismatched shots");
  std::vector<std::size_t> order(predicted.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // ties by shot order: the table does not depend on the sort's stability
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return predicted[a] < predicted[b] || (predicted[a] == predicted[b] && a < b);
  });
  std::vector<CalibrationBin> table;
  const std::size_t n = order.size();
  for (int b = 0; b < bins; ++b) {
    const std::size_t from = n * static_cast<std::size_t>(b) / static_cast<std::size_t>(bins);
    const std::size_t to = n * static_cast<std::size_t>(b + 1) / static_cast<std::size_t>(bins);
    if (from == to) continue;
    CalibrationBin bin;
    bin.low = predicted[order[from]];
    bin.high = predicted[order[to - 1]];
    for (std::size_t i = from; i < to; ++i) {
      bin.predicted += predicted[order[i]];
      bin.actual += goals[order[i]];
    }
    bin.shots = static_cast<int>(to - from);
    bin.predicted /= bin.shots;
    bin.actual /= bin.shots;
    table.push_back(bin);
  }
  return table;
}

std::vector<simcore::ShotAttempt> shot_attempts_from_stats(const nlohmann::json& stats, const std::string& source) {
  std::vector<simcore::ShotAttempt> attempts;
  base::JsonReader reader(stats, source);
  reader.items(
      "attempts", attempts,
      [&](simcore::ShotAttempt& shot) {
        std::string team;
        reader.field("team", team, base::kRequired);
        shot.team = team == "right" ? simcore::Side::kRight : simcore::Side::kLeft;
        if (team != "left" && team != "right") reader.fail("team", "must be \"left\" or \"right\"");
        reader.field("unum", shot.unum);
        reader.field("time", shot.time);
        reader.field("distance", shot.distance, base::kRequired);
        reader.field("angle", shot.angle, base::kRequired);
        reader.field("goalie_gap", shot.goalie_gap, base::kRequired);
        reader.field("blockers", shot.blockers, base::kRequired);
        reader.field("elevation", shot.elevation, base::kRequired);
        reader.field("on_target", shot.on_target, base::kRequired);
        reader.field("goal", shot.goal, base::kRequired);
      },
      base::kRequired);
  return attempts;
}

void add_expected_goals(simcore::Tally& tally, const ShotQualityModel& model) {
  for (simcore::TeamTally& team : tally.teams) team.expected_goals = 0;
  for (const simcore::ShotAttempt& shot : tally.shot_attempts) {
    tally.teams[static_cast<std::size_t>(simcore::index_of(shot.team))].expected_goals += model.probability(shot);
  }
}

}  // namespace teamtune::measure
