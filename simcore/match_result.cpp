#include "simcore/match_result.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/text.h"

namespace teamtune::simcore {

namespace {

nlohmann::json share(int hits, int samples) {
  return samples > 0 ? nlohmann::json(static_cast<double>(hits) / samples) : nlohmann::json(nullptr);
}

// The cells that occurred, by situation and kind name: [decisions, kicks, kept, on_target]
// (docs/FILE-FORMATS.md, MatchResult).
nlohmann::json profile_json(const BehaviourProfile& profile) {
  nlohmann::json by_situation = nlohmann::json::object();
  for (std::size_t at = 0; at < profile.cells.size(); ++at) {
    const ProfileCell& cell = profile.cells[at];
    if (cell.decisions == 0 && cell.kicks == 0) continue;
    const int situation = static_cast<int>(at) / profile.kinds;
    const int kind = static_cast<int>(at) % profile.kinds;
    by_situation[agent::situation_label(situation)][agent::action_kind_label(kind)] = {cell.decisions, cell.kicks,
                                                                                       cell.kept, cell.on_target};
  }
  return by_situation;
}

nlohmann::json team_json(const Tally& tally, Side side, double possession_total) {
  const TeamTally& team = tally.teams[index_of(side)];
  int attempts = 0;
  int on_target = 0;
  for (const ShotAttempt& shot : tally.shot_attempts) {
    if (shot.team != side) continue;
    ++attempts;
    on_target += shot.on_target ? 1 : 0;
  }
  return {{"kicks", team.kicks},
          {"passes_attempted", team.passes_attempted},
          {"passes_completed", team.passes_completed},
          {"shots", team.shots},
          {"shot_attempts", attempts},
          {"shots_on_target", on_target},
          {"expected_goals", team.expected_goals},
          {"outs", team.outs},
          {"possession", possession_total > 0 ? team.possession_seconds / possession_total : 0.0},
          {"attacking_third", tally.play_on_seconds > 0 ? team.attacking_third_seconds / tally.play_on_seconds : 0.0},
          {"decisions", team.decisions},
          {"team_agreement", share(team.agreement_hits, team.agreement_samples)},
          {"oracle_agreement", share(team.oracle_hits, team.oracle_samples)},
          {"profile", profile_json(team.profile)}};
}

// to the millimetre (or thousandth): enough for the shot-quality model, a third of the text
double rounded(double value) { return std::round(value * 1000.0) / 1000.0; }

nlohmann::json attempts_json(const std::vector<ShotAttempt>& attempts) {
  nlohmann::json list = nlohmann::json::array();
  for (const ShotAttempt& shot : attempts) {
    list.push_back({{"team", side_name(shot.team)},
                    {"unum", shot.unum},
                    {"time", rounded(shot.time)},
                    {"distance", rounded(shot.distance)},
                    {"angle", rounded(shot.angle)},
                    {"goalie_gap", rounded(shot.goalie_gap)},
                    {"blockers", shot.blockers},
                    {"elevation", rounded(shot.elevation)},
                    {"on_target", shot.on_target},
                    {"goal", shot.goal}});
  }
  return list;
}

}  // namespace

nlohmann::json MatchResult::to_json() const {
  nlohmann::json goals_json = nlohmann::json::array();
  for (const GoalEvent& goal : goals) {
    goals_json.push_back({{"type", "goal"},
                          {"time", goal.time},
                          {"half", goal.half},
                          {"team", side_name(goal.team)},
                          {"scorer", goal.scorer},
                          {"own_goal", goal.own_goal}});
  }
  const double possession_total = tally.teams[0].possession_seconds + tally.teams[1].possession_seconds;
  return {{"seed", seed},
          {"teams", {{"left", left_team}, {"right", right_team}}},
          {"score", {{"left", score[0]}, {"right", score[1]}}},
          {"hash", base::hash_hex(hash)},
          {"events", goals_json},
          {"stats",
           {{"left", team_json(tally, Side::kLeft, possession_total)},
            {"right", team_json(tally, Side::kRight, possession_total)},
            {"kick_ins", tally.kick_ins},
            {"corner_kicks", tally.corner_kicks},
            {"goal_kicks", tally.goal_kicks},
            {"drop_balls", tally.drop_balls},
            {"attempts", attempts_json(tally.shot_attempts)}}},
          {"field", {{"length", field_length}, {"width", field_width}}},
          {"simulated_seconds", simulated_seconds},
          {"game_seconds", game_seconds},
          {"wall_seconds", wall_seconds}};
}

std::string MatchResult::summary() const {
  std::ostringstream line;
  line.setf(std::ios::fixed);
  line.precision(2);
  line << left_team << " " << score[0] << " - " << score[1] << " " << right_team << "  (seed " << seed
       << ", " << game_seconds << " s of play in " << wall_seconds << " s, hash " << base::hash_hex(hash) << ")";
  return line.str();
}

}  // namespace teamtune::simcore
