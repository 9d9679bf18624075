#include "simcore/match_record.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>


namespace teamtune::simcore {
namespace {

std::int32_t millimetres(double metres) { return static_cast<std::int32_t>(std::lround(metres * 1000.0)); }

}  // namespace

void MatchRecorder::frame(const MatchState& state, const Physics& physics, double time, double game_time) {
  frames_.push_back(static_cast<std::int32_t>(std::lround(time * 1000.0)));
  frames_.push_back(static_cast<std::int32_t>(std::lround(game_time * 1000.0)));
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
  const std::size_t width = frame_width();
  nlohmann::json frames = nlohmann::json::array();
  for (std::size_t start = 0; start + width <= frames_.size(); start += width) {
    frames.push_back(std::vector<std::int32_t>(frames_.begin() + static_cast<std::ptrdiff_t>(start),
                                               frames_.begin() + static_cast<std::ptrdiff_t>(start + width)));
  }
  record["frames"] = std::move(frames);
  record["events"] = events_;
  record["result"] = result.to_json();
  return record;
}

}  // namespace teamtune::simcore
