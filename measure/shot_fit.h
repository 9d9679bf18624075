// The fit of the shot-quality model (`teamtune shots fit`; docs/TUNING.md, "Expected
// goals"): the matches it plays — pairings of teams, each team on both sides — the model
// fitted on the shot attempts of some, and its calibration and log loss on the attempts
// of others it never saw. The matches are played by the caller (a MatchPlayer), so that
// they can run in worker processes.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "agent/team.h"
#include "measure/shot_quality.h"
#include "simcore/match_state.h"

namespace teamtune::measure {

struct Pairing {
  agent::TeamSpec first;
  agent::TeamSpec second;
};

// "TEAM:TEAM,...", as --pairings gives them. @throws std::invalid_argument naming
// --pairings and the item at fault.
std::vector<Pairing> parse_pairings(const std::string& text);

// One match a fit plays.
struct FitMatch {
  std::uint64_t seed = 0;
  agent::TeamSpec left;
  agent::TeamSpec right;
  std::string label;  // names it in failures, e.g. "fitting match 3 (seed 2, mrb vs chaser)"
};

// `matches` per pairing from `first_seed` on, the two teams swapping sides every match:
// each seed is played once with each team on the left. `what` names the set in labels.
std::vector<FitMatch> pairing_matches(const std::vector<Pairing>& pairings, int matches, std::uint64_t first_seed,
                                      const std::string& what);

// The shot attempts of played matches.
struct Shots {
  std::vector<simcore::ShotAttempt> attempts;
  int matches = 0;

  int goals() const;
};

// Plays matches and returns each one's statistics (MatchResult::to_json()["stats"]), in
// their order; throws (base::Failure) when one could not be played.
using MatchPlayer = std::function<std::vector<nlohmann::json>(std::span<const FitMatch>)>;
// Told after every chunk of matches: the shots so far, of how many matches in all.
using ShotsProgress = std::function<void(const Shots& so_far, std::size_t matches)>;

// Every match's shot attempts, played in chunks of kShotsChunk matches so that progress
// can be told.
inline constexpr std::size_t kShotsChunk = 40;
Shots play_shots(const std::vector<FitMatch>& matches, const MatchPlayer& play, const ShotsProgress& progress);

// Mean log loss of predicted probabilities against the goals (0 or 1), and of the constant
// base rate `rate` for comparison; predictions are clamped to [1e-12, 1 - 1e-12].
struct LogLosses {
  double model = 0;
  double base_rate = 0;
};
LogLosses log_losses(const std::vector<double>& predicted, const std::vector<int>& goals, double rate);

struct ShotFit {
  ShotQualityModel model;                   // fitted, with its shots, goals and `fitted_on`
  std::vector<CalibrationBin> calibration;  // on the held-out shots, by decile of the prediction
  LogLosses held_out;                       // on the held-out shots, the base rate the fitting shots'
};
// The model fitted on `fitting`'s attempts (fit_logistic), and how it does on `held_out`'s.
// @throws std::invalid_argument without shots, or without both goals and misses, to fit.
ShotFit fit_shot_model(const Shots& fitting, const Shots& held_out, const std::string& fitted_on);

}  // namespace teamtune::measure
