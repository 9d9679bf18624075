#include "agent/kick_model.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace teamtune::agent {

// agent/data/kick_calibration.json, embedded by CMake (kick_calibration_data.cpp)
extern const char* const kKickCalibrationJson;

const KickModel& KickModel::calibrated() {
  static const KickModel model = from_json_text(kKickCalibrationJson, "agent/data/kick_calibration.json");
  return model;
}

KickModel KickModel::from_json_text(const std::string& text, const std::string& source) {
  KickModel model;
  try {
    const nlohmann::json document = nlohmann::json::parse(text);
    if (document.at("format") != "teamtune-kick-calibration" || document.at("version") != 1) {
      throw std::invalid_argument(source + ": not a version 1 kick calibration");
    }
    model.angles_ = document.at("angles").get<std::vector<double>>();
    model.powers_ = document.at("powers").get<std::vector<double>>();
    model.distances_ = document.at("rest_distance").get<std::vector<std::vector<double>>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  if (model.angles_.empty() || model.powers_.size() < 2 || model.distances_.size() != model.angles_.size()) {
    throw std::invalid_argument(source + ": rest_distance must have one row per angle");
  }
  for (const auto& row : model.distances_) {
    if (row.size() != model.powers_.size()) throw std::invalid_argument(source + ": rest_distance row length");
  }
  return model;
}

namespace {

// index of the table angle nearest to `angle`
std::size_t nearest(const std::vector<double>& values, double x) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (std::abs(values[i] - x) < std::abs(values[best] - x)) best = i;
  }
  return best;
}

}  // namespace

double KickModel::rest_distance(double vertical_angle, double power) const {
  const auto& row = distances_[nearest(angles_, vertical_angle)];
  if (power <= powers_.front()) return row.front() * power / powers_.front();
  for (std::size_t i = 1; i < powers_.size(); ++i) {
    if (power <= powers_[i]) {
      const double f = (power - powers_[i - 1]) / (powers_[i] - powers_[i - 1]);
      return row[i - 1] + f * (row[i] - row[i - 1]);
    }
  }
  return row.back();
}

KickChoice KickModel::strongest(double vertical_angle) const {
  const std::size_t a = nearest(angles_, vertical_angle);
  const auto& row = distances_[a];
  const std::size_t best = static_cast<std::size_t>(std::max_element(row.begin(), row.end()) - row.begin());
  return {angles_[a], powers_[best], row[best]};
}

double KickModel::max_distance() const {
  double best = 0;
  for (const auto& row : distances_) best = std::max(best, *std::max_element(row.begin(), row.end()));
  return best;
}

KickChoice KickModel::for_distance(double distance) const {
  for (std::size_t a = 0; a < angles_.size(); ++a) {
    const auto& row = distances_[a];
    // powers are ascending and so, up to noise, are distances: take the first bracket
    if (distance <= row.front()) return {angles_[a], powers_.front() * std::max(0.0, distance) / row.front(), distance};
    for (std::size_t i = 1; i < powers_.size(); ++i) {
      if (distance <= row[i]) {
        const double f = (distance - row[i - 1]) / (row[i] - row[i - 1]);
        return {angles_[a], powers_[i - 1] + f * (powers_[i] - powers_[i - 1]), distance};
      }
    }
  }
  // beyond every kick: the farthest one
  KickChoice best = strongest(angles_.front());
  for (double angle : angles_) {
    const KickChoice c = strongest(angle);
    if (c.rest_distance > best.rest_distance) best = c;
  }
  return best;
}

}  // namespace teamtune::agent
