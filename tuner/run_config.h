// Everything that decides a tuning run's trials: the search, the parameter space, the
// objective (matches, seeds, opponents, match config), the validation and the stopping
// rules. Stored as the run's config_json; the source of truth for resume, validate,
// reproduce and best (docs/TUNING.md). Its format is tuner/run_config_format.cpp, its
// seeds tuner/match_plan.h, a stored run's config tuner/stored_run.h.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "agent/team.h"
#include "evaluator/weights.h"
#include "simcore/match_config.h"
#include "tuner/parameters.h"
#include "tuner/stopping_rules.h"
#include "tuner/sweep_axes.h"
#include "tuner/terms.h"

namespace teamtune::tuner {

inline constexpr const char* kRunConfigFormat = "teamtune-run-config";
// Version 2 stores the objective's terms, the population and the race; version 1 (the
// legacy objective, no race) is read too.
inline constexpr int kRunConfigVersion = 2;
// Version 1's objective, which the legacy terms reproduce bit for bit.
inline constexpr const char* kLegacyObjectiveDefinition =
    "mean goal difference + mean possession difference / (4 K)";

// Racing (docs/TUNING.md, "Racing"): how challengers meet the incumbent on common seed
// blocks, and how the final race on fresh blocks chooses the run's best.
struct RaceRules {
  double level = 0.05;          // a challenger is dropped when worse at this one-sided level
  int max_blocks = 8;           // blocks of the training seeds an incumbent plays at most
  int final_candidates = 8;     // the trials with the highest objectives that race at the end
  int final_blocks = 6;         // fresh blocks the final race plays at most
  std::uint64_t first_seed = 2000001;  // the final race's seeds first_seed, first_seed + 1, ...
  bool operator==(const RaceRules& other) const = default;
};

// A screen (docs/ANALYSIS.md, "Screening"): Morris' elementary effects of every weight of
// the parameter space (tuner/morris.h, analysis/screen.h), its design drawn from the run
// seed; trial n plays the design's point n in the space's box. Its algorithm is SCREEN.
inline constexpr const char* kScreenAlgorithm = "SCREEN";
struct ScreenSpec {
  int trajectories = 10;  // r; the screen plays r (k + 1) points
  int levels = 4;         // p, the grid's levels per coordinate
  bool operator==(const ScreenSpec& other) const = default;
};

struct RunConfig {
  // NLopt's name (nlopt_algorithm_to_string), or CMAES (pagmo's); the default won the
  // comparison of docs/TUNING.md
  std::string algorithm = "LN_COBYLA";
  // for algorithms that need one (MLSL, AUGLAG; `tune` gives them the default algorithm
  // unless told otherwise); "" for the others
  std::string local_algorithm;
  std::uint64_t seed = 1;               // the search's seed (nlopt_srand; CMA-ES's), < 2^63
  std::optional<int> population;        // CMA-ES's lambda; absent: 4 + floor(3 ln n)
  // parameter space
  std::vector<evaluator::TacticalSituation> situations = parse_situations({}, "");  // catalogue order
  std::vector<evaluator::GoalId> goals = parse_goals({}, "");
  double lower = 0;
  double upper = 1;
  double initial_step = 0.25;           // the initial step of every coordinate (CMA-ES: its sigma)
  evaluator::Weights start = evaluator::Weights::defaults();
  // objective
  Objective objective = Objective::defaults();
  int matches = 16;                     // K per trial
  std::vector<agent::TeamSpec> opponents;  // the pool; each is met on both sides
  std::uint64_t first_seed = 1;         // training seeds first_seed, first_seed + 1, ...
  simcore::MatchConfig match_config;
  // validation on held-out seeds
  int validation_matches = 100;         // at the end of a run, for best and default; 0: none
  std::uint64_t validation_first_seed = 1000001;
  std::optional<RaceRules> race;        // absent: no racing, the best trial is the highest objective
  std::vector<SweepAxis> sweep;         // SWEEP: its 1 or 2 axes; empty for a search
  std::optional<ScreenSpec> screen;     // SCREEN: its design; absent for a search
  StoppingRules stopping;

  // The default opponent pool: mrb (the default weights) and chaser, by name and as teams.
  static std::vector<std::string> default_opponent_names();
  static std::vector<agent::TeamSpec> default_opponents();

  ParameterSpace space() const;
  bool is_sweep() const { return !sweep.empty(); }
  // SWEEP: the grid's points, each one value per axis, the last axis fastest (row-major);
  // trial n is point n - 1.
  std::vector<std::vector<double>> sweep_points() const;
  // SWEEP: the start weights with each axis' weight set to the point's value.
  evaluator::Weights sweep_weights(const std::vector<double>& point) const;
  bool is_screen() const { return screen.has_value(); }
  // SCREEN: the design's points in the space's box [lower, upper]^k, in trial order.
  std::vector<std::vector<double>> screen_points() const;
  // The training seeds: one per round of 2 x |opponents| matches.
  std::vector<std::uint64_t> training_seeds() const;
  // The seeds of training block b (block 0: training_seeds()) and of the final race's
  // block b: each block one pass of the match plan on seeds of its own.
  std::vector<std::uint64_t> block_seeds(int block) const;
  std::vector<std::uint64_t> final_block_seeds(int block) const;
  // The held-out seeds for `count` matches; they never meet the training seeds (checked).
  std::vector<std::uint64_t> validation_seeds(int count) const;
  // Checks every setting, a search's algorithm, local algorithm and stopping rules too
  // (tuner/search.h); throws std::invalid_argument naming the flag (tuner/run_flags.h).
  void check() const;
  void check_race() const;
  void check_sweep() const;
  void check_screen() const;
  void check_every_point_played(const std::string& kind, std::int64_t points, const std::string& design,
                                const std::string& smaller) const;

  nlohmann::json to_json() const;
  // @throws std::invalid_argument naming `source` and the key.
  static RunConfig from_json(const nlohmann::json& document, const std::string& source);
};

}  // namespace teamtune::tuner
