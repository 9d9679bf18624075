#include "simcore/match_record.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>


namespace teamtune::simcore {
namespace {

std::int32_t millimetres(double metres) { return static_cast<std::int32_t>(std::lround(metres * 1000.0)); }
std::int32_t milliseconds(double seconds) { return static_cast<std::int32_t>(std::lround(seconds * 1000.0)); }

// rows of `width` integers
nlohmann::json rows_of(const std::vector<std::int32_t>& values, std::size_t width) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t start = 0; start + width <= values.size(); start += width) {
    rows.push_back(std::vector<std::int32_t>(values.begin() + static_cast<std::ptrdiff_t>(start),
                                             values.begin() + static_cast<std::ptrdiff_t>(start + width)));
  }
  return rows;
}

}  // namespace

void MatchRecorder::frame(const MatchState& state, const Physics& physics, double time, double game_time) {
  frames_.push_back(milliseconds(time));
  frames_.push_back(milliseconds(game_time));
  frames_.push_back(static_cast<std::int32_t>(state.mode));
  frames_.push_back(index_of(state.mode_side));
  frames_.push_back(state.score[0]);
  frames_.push_back(state.score[1]);
  const Eigen::Vector3d ball = physics.position(kBallBody);
  frames_.push_back(millimetres(ball.x()));
  frames_.push_back(millimetres(ball.y()));
  frames_.push_back(millimetres(ball.z()));
  for (int i = 0; i < players_; ++i) {
    const Eigen::Vector3d p = physics.position(player_body(i));
    frames_.push_back(millimetres(p.x()));
    frames_.push_back(millimetres(p.y()));
  }
  for (int i = 0; i < players_; ++i) {
    const agent::DecisionReport& d = state.decisions[i];
    frames_.push_back(d.valid ? d.situation : -1);
    frames_.push_back(d.valid ? d.team_action : -1);
    if (d.valid && d.team_action >= 0) team_actions_.insert(d.team_action);  // the goalie takes none
  }
}

void MatchRecorder::event(double time, double game_time, GameMode mode, Side side, const std::array<int, 2>& score) {
  events_.push_back({{"time", time},
                     {"game_time", game_time},
                     {"mode", game_mode_name(mode)},
                     {"side", side_name(side)},
                     {"score", {score[0], score[1]}}});
}

void MatchRecorder::decision(double time, int player, const agent::DecisionReport& report) {
  decisions_.insert(decisions_.end(), {milliseconds(time), player, report.situation, report.action_kind, report.skill});
}

void MatchRecorder::touch(double time, double game_time, int player, bool kicked) {
  touches_.insert(touches_.end(), {milliseconds(time), milliseconds(game_time), player, kicked ? 1 : 0});
}

void MatchRecorder::placement(double time) { placements_.push_back(milliseconds(time)); }

nlohmann::json MatchRecorder::to_json(const nlohmann::json& header, const MatchResult& result) const {
  nlohmann::json record = header;
  record["format"] = "teamtune-match-record";
  record["version"] = kMatchRecordVersion;
  record["frame_interval_steps"] = every_steps_;
  record["frame_columns"] = {"time_ms",   "game_time_ms", "mode",      "mode_side", "score_left",
                             "score_right", "ball_x_mm",  "ball_y_mm", "ball_z_mm", "players_xy_mm...",
                             "players_situation_and_team_action..."};
  record["modes"] = nlohmann::json::array();
  for (int m = 0; m <= static_cast<int>(GameMode::kGameOver); ++m) {
    record["modes"].push_back(game_mode_name(static_cast<GameMode>(m)));
  }
  record["frames"] = rows_of(frames_, frame_width());
  record["events"] = events_;
  record["decision_columns"] = {"time_ms", "player", "situation", "action_kind", "skill"};
  record["decisions"] = rows_of(decisions_, 5);
  record["touch_columns"] = {"time_ms", "game_time_ms", "player", "kicked"};
  record["touches"] = rows_of(touches_, 4);
  record["placements_ms"] = placements_;
  record["result"] = result.to_json();
  return record;
}

}  // namespace teamtune::simcore
