#include "measure/shot_fit.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "base/field_error.h"

namespace teamtune::measure {

std::vector<Pairing> parse_pairings(const std::string& text) {
  std::vector<Pairing> pairings;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos) throw base::field_error("", "--pairings", item, "must be TEAM:TEAM");
    try {
      pairings.push_back({agent::parse_team_spec(item.substr(0, colon)), agent::parse_team_spec(item.substr(colon + 1))});
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--pairings: " + std::string(e.what()));
    }
  }
  if (pairings.empty()) throw base::field_error("", "--pairings", text, "names no pairing");
  return pairings;
}

std::vector<FitMatch> pairing_matches(const std::vector<Pairing>& pairings, int matches, std::uint64_t first_seed,
                                      const std::string& what) {
  std::vector<FitMatch> list;
  for (const Pairing& pairing : pairings) {
    for (int i = 0; i < matches; ++i) {
      const bool swapped = i % 2 == 1;
      FitMatch match;
      match.seed = first_seed + static_cast<std::uint64_t>(i / 2);
      match.left = swapped ? pairing.second : pairing.first;
      match.right = swapped ? pairing.first : pairing.second;
      match.label = what + " match " + std::to_string(list.size() + 1) + " (seed " + std::to_string(match.seed) + ", " +
                    match.left.name + " vs " + match.right.name + ")";
      list.push_back(std::move(match));
    }
  }
  return list;
}

int Shots::goals() const {
  return static_cast<int>(std::count_if(attempts.begin(), attempts.end(), [](const simcore::ShotAttempt& shot) { return shot.goal; }));
}

Shots play_shots(const std::vector<FitMatch>& matches, const MatchPlayer& play, const ShotsProgress& progress) {
  Shots shots;
  for (std::size_t from = 0; from < matches.size(); from += kShotsChunk) {
    const std::span<const FitMatch> chunk(matches.data() + from, std::min(kShotsChunk, matches.size() - from));
    const std::vector<nlohmann::json> stats = play(chunk);
    if (stats.size() != chunk.size()) throw std::logic_error("play_shots: one statistics object per match expected");
    for (std::size_t i = 0; i < chunk.size(); ++i) {
      for (const simcore::ShotAttempt& shot : shot_attempts_from_stats(stats[i], chunk[i].label)) {
        shots.attempts.push_back(shot);
      }
      ++shots.matches;
    }
    if (progress) progress(shots, matches.size());
  }
  return shots;
}

LogLosses log_losses(const std::vector<double>& predicted, const std::vector<int>& goals, double rate) {
  double model = 0;
  double constant = 0;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const double p = std::clamp(predicted[i], 1e-12, 1 - 1e-12);
    model -= goals[i] != 0 ? std::log(p) : std::log(1 - p);
    constant -= goals[i] != 0 ? std::log(rate) : std::log(1 - rate);
  }
  const auto n = static_cast<double>(goals.size());
  return {model / n, constant / n};
}

ShotFit fit_shot_model(const Shots& fitting, const Shots& held_out, const std::string& fitted_on) {
  std::vector<ShotFeatures> features;
  std::vector<int> goals;
  for (const simcore::ShotAttempt& shot : fitting.attempts) {
    features.push_back(shot_features(shot));
    goals.push_back(shot.goal ? 1 : 0);
  }
  ShotFit fit;
  fit.model.coefficients = fit_logistic(features, goals);
  fit.model.shots = static_cast<int>(fitting.attempts.size());
  fit.model.goals = fitting.goals();
  fit.model.fitted_on = fitted_on;

  std::vector<double> predicted;
  std::vector<int> outcomes;
  for (const simcore::ShotAttempt& shot : held_out.attempts) {
    predicted.push_back(fit.model.probability(shot));
    outcomes.push_back(shot.goal ? 1 : 0);
  }
  fit.calibration = calibration(predicted, outcomes);
  fit.held_out = log_losses(predicted, outcomes, static_cast<double>(fit.model.goals) / fit.model.shots);
  return fit;
}

}  // namespace teamtune::measure
