// The match record: positions, modes and score over time, for the replay viewer.
// Its format is versioned and documented in docs/FILE-FORMATS.md.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "simcore/match_result.h"
#include "simcore/match_state.h"
#include "simcore/physics.h"

namespace teamtune::simcore {

inline constexpr int kMatchRecordVersion = 1;

class MatchRecorder {
 public:
  MatchRecorder(int every_steps, int players) : every_steps_(every_steps), players_(players) {}

  int every_steps() const { return every_steps_; }
  // Appends one frame of the current state.
  void frame(const MatchState& state, const Physics& physics, double time, double game_time);
  // A referee event (mode change), with its simulated time.
  void event(double time, double game_time, GameMode mode, Side side, const std::array<int, 2>& score);
  // A decision taken (every one, for recounting the behaviour profile).
  void decision(double time, int player, const agent::DecisionReport& report);
  // A touch of the ball by another player than the last, or any kick that took effect.
  void touch(double time, double game_time, int player, bool kicked);
  // The ball placed for a restart.
  void placement(double time);

  std::size_t frame_count() const { return frames_.size() / frame_width(); }
  // The team-action codes the frames hold (the goalie's -1 aside).
  const std::set<std::int32_t>& team_actions() const { return team_actions_; }
  // The whole record as JSON; `header` carries seed, teams, config and the names of the
  // situations and team actions the decision layer gives the codes
  // (measure/match_record.h writes it).
  nlohmann::json to_json(const nlohmann::json& header, const MatchResult& result) const;

 private:
  // time, clock, mode, side, score x2, ball xyz, then x, y per player, then situation and
  // team-action code per player (-1 without a decision layer)
  std::size_t frame_width() const { return 6 + 3 + 4 * static_cast<std::size_t>(players_); }

  int every_steps_;
  int players_;
  std::vector<std::int32_t> frames_;  // frame_width() integers per frame (see FILE-FORMATS)
  std::set<std::int32_t> team_actions_;  // codes seen, named in the record's header
  nlohmann::json events_ = nlohmann::json::array();
  std::vector<std::int32_t> decisions_;  // time_ms, player, situation, action kind, skill
  std::vector<std::int32_t> touches_;    // time_ms, game_time_ms, player, kicked
  std::vector<std::int32_t> placements_; // time_ms
};

}  // namespace teamtune::simcore
