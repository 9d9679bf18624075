// MatchResult: what a match produced, for the command line, the tuner and the database.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "simcore/match_state.h"

namespace teamtune::simcore {

// The figures of a match's statistics that an objective is made of, left and right: what
// readers of the statistics (MatchResult::to_json()["stats"], as workers send it and the
// trial database stores it) take from them.
struct StatsSummary {
  std::array<double, 2> possession{};       // share of play-on time
  std::array<double, 2> expected_goals{};   // (measure/shot_quality.h)
  std::array<double, 2> attacking_third{};  // share of play-on time with the ball in the third each attacks
  std::array<int, 2> shots_on_target{};
};

// The summary of a statistics object. @throws nlohmann::json::exception when a side or one
// of its figures is missing or not a number.
StatsSummary read_stats_summary(const nlohmann::json& stats);
// A statistics object of the summary's figures alone, in the shape MatchResult writes them.
nlohmann::json stats_summary_json(const StatsSummary& summary);

struct MatchResult {
  std::uint64_t seed = 0;
  std::string left_team;
  std::string right_team;
  std::array<int, 2> score{};   // left, right
  std::vector<GoalEvent> goals;
  Tally tally;
  double field_length = 0;      // m, as drawn for this seed
  double field_width = 0;       // m
  std::uint64_t hash = 0;       // state hash (docs/DETERMINISM.md)
  std::vector<std::uint64_t> hash_checkpoints;  // the running hash after each simulated second
  double simulated_seconds = 0; // including the time before kick-offs
  double game_seconds = 0;      // the match clock at the end
  double wall_seconds = 0;      // not part of the hash

  int goal_difference(Side side) const {
    const int d = score[0] - score[1];
    return side == Side::kLeft ? d : -d;
  }
  StatsSummary stats_summary() const;
  nlohmann::json to_json() const;
  std::string summary() const;  // one line for a terminal
};

}  // namespace teamtune::simcore
