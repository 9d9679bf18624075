#include "simcore/match_result.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <type_traits>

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

// The members of a side's statistics beside the summary's figures.
nlohmann::json team_json(const Tally& tally, Side side) {
  const TeamTally& team = tally.teams[index_of(side)];
  int attempts = 0;
  for (const ShotAttempt& shot : tally.shot_attempts) attempts += shot.team == side ? 1 : 0;
  return {{"kicks", team.kicks},
          {"passes_attempted", team.passes_attempted},
          {"passes_completed", team.passes_completed},
          {"shots", team.shots},
          {"shot_attempts", attempts},
          {"outs", team.outs},
          {"decisions", team.decisions},
          {"team_agreement", share(team.agreement_hits, team.agreement_samples)},
          {"oracle_agreement", share(team.oracle_hits, team.oracle_samples)},
          {"profile", profile_json(team.profile)}};
}

// The summary's members, each a figure per side: one list for its reader and its writer.
template <class Summary, class Visit>
void for_each_figure(Summary& summary, Visit&& visit) {
  visit("possession", summary.possession);
  visit("expected_goals", summary.expected_goals);
  visit("attacking_third", summary.attacking_third);
  visit("shots_on_target", summary.shots_on_target);
}

constexpr const char* kSides[] = {"left", "right"};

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

StatsSummary read_stats_summary(const nlohmann::json& stats) {
  StatsSummary summary;
  for_each_figure(summary, [&stats](const char* key, auto& figure) {
    using Value = typename std::decay_t<decltype(figure)>::value_type;
    for (std::size_t side = 0; side < 2; ++side) figure[side] = stats.at(kSides[side]).at(key).get<Value>();
  });
  return summary;
}

nlohmann::json stats_summary_json(const StatsSummary& summary) {
  nlohmann::json stats{{kSides[0], nlohmann::json::object()}, {kSides[1], nlohmann::json::object()}};
  for_each_figure(summary, [&stats](const char* key, const auto& figure) {
    for (std::size_t side = 0; side < 2; ++side) stats[kSides[side]][key] = figure[side];
  });
  return stats;
}

StatsSummary MatchResult::stats_summary() const {
  StatsSummary summary;
  const double possession_total = tally.teams[0].possession_seconds + tally.teams[1].possession_seconds;
  for (std::size_t side = 0; side < 2; ++side) {
    const TeamTally& team = tally.teams[side];
    summary.possession[side] = possession_total > 0 ? team.possession_seconds / possession_total : 0.0;
    summary.expected_goals[side] = team.expected_goals;
    summary.attacking_third[side] =
        tally.play_on_seconds > 0 ? team.attacking_third_seconds / tally.play_on_seconds : 0.0;
  }
  for (const ShotAttempt& shot : tally.shot_attempts) summary.shots_on_target[index_of(shot.team)] += shot.on_target ? 1 : 0;
  return summary;
}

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
  nlohmann::json stats = stats_summary_json(stats_summary());
  stats["left"].update(team_json(tally, Side::kLeft));
  stats["right"].update(team_json(tally, Side::kRight));
  stats.update({{"kick_ins", tally.kick_ins},
                {"corner_kicks", tally.corner_kicks},
                {"goal_kicks", tally.goal_kicks},
                {"drop_balls", tally.drop_balls},
                {"attempts", attempts_json(tally.shot_attempts)}});
  return {{"seed", seed},
          {"teams", {{"left", left_team}, {"right", right_team}}},
          {"score", {{"left", score[0]}, {"right", score[1]}}},
          {"hash", base::hash_hex(hash)},
          {"events", goals_json},
          {"stats", std::move(stats)},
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
