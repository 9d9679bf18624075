// The behaviour profile of a match's statistics (docs/ANALYSIS.md, "Behaviour profiles")
// against the same counts made again from the match record of the same match: its
// decisions, touches, placed balls, goals and shot attempts, by the rules the docs state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "agent/team.h"
#include "measure/play_match.h"
#include "simcore/match_config.h"

namespace teamtune::measure {
namespace {

using Key = std::tuple<std::string, std::string, std::string>;  // side, situation, kind
using Counts = std::map<Key, std::vector<int>>;                 // decisions, kicks, kept, on_target

Counts stored_profile(const nlohmann::json& stats) {
  Counts counts;
  for (const char* side : {"left", "right"}) {
    for (const auto& [situation, kinds] : stats.at(side).at("profile").items()) {
      for (const auto& [kind, cell] : kinds.items()) counts[{side, situation, kind}] = cell.get<std::vector<int>>();
    }
  }
  return counts;
}

// Everything the record tells in one timeline. Within one simulation step the referee
// rules on touches first, then on goals and restarts; the agents decide after it.
struct Event {
  int time_ms = 0;
  int order = 0;  // 0 touch, 1 goal or placed ball, 2 decision
  enum Kind { kTouch, kGoal, kPlacement, kDecision } kind = kTouch;
  int player = -1;
  int value = 0;          // touch: kicked; goal: scoring side (0 left); decision: situation
  int action_kind = -1;   // decision
  int game_time_ms = 0;   // touch
};

Counts recounted_profile(const nlohmann::json& record) {
  const int per_team = record.at("players_per_team").get<int>();
  const auto side_of = [&](int player) { return player < per_team ? "left" : "right"; };
  const std::vector<std::string> situations = record.at("situations").get<std::vector<std::string>>();
  const std::vector<std::string> kinds = record.at("action_kinds").get<std::vector<std::string>>();

  std::vector<Event> timeline;
  for (const auto& row : record.at("touches")) {
    timeline.push_back({row[0].get<int>(), 0, Event::kTouch, row[2].get<int>(), row[3].get<int>(), -1,
                        row[1].get<int>()});
  }
  for (const auto& event : record.at("events")) {
    if (event.at("mode") != "goal") continue;
    const int time_ms = static_cast<int>(std::lround(event.at("time").get<double>() * 1000));
    timeline.push_back({time_ms, 1, Event::kGoal, -1, event.at("side") == "left" ? 0 : 1});
  }
  for (const auto& time_ms : record.at("placements_ms")) timeline.push_back({time_ms.get<int>(), 1, Event::kPlacement});
  for (const auto& row : record.at("decisions")) {
    timeline.push_back(
        {row[0].get<int>(), 2, Event::kDecision, row[1].get<int>(), row[2].get<int>(), row[3].get<int>()});
  }
  std::stable_sort(timeline.begin(), timeline.end(), [](const Event& a, const Event& b) {
    return std::tie(a.time_ms, a.order) < std::tie(b.time_ms, b.order);
  });

  // the shot attempts on target, by kicker and game time
  const nlohmann::json& attempts = record.at("result").at("stats").at("attempts");
  const auto on_target = [&](int player, int game_time_ms) {
    for (const auto& shot : attempts) {
      if (shot.at("team") == side_of(player) && shot.at("unum").get<int>() == player % per_team + 1 &&
          std::abs(shot.at("time").get<double>() * 1000 - game_time_ms) < 1.5) {
        return shot.at("on_target").get<bool>();
      }
    }
    return false;
  };

  Counts counts;
  const auto cell = [&](int player, int situation, int kind) -> std::vector<int>& {
    std::vector<int>& c = counts[{side_of(player), situations.at(situation), kinds.at(kind)}];
    c.resize(4);
    return c;
  };
  struct Latest {
    int situation = -1;
    int kind = -1;
  };
  std::vector<Latest> latest(static_cast<std::size_t>(2 * per_team));
  struct Play {
    int kicker, situation, kind;
    bool on_target;
  };
  std::optional<Play> open;
  const auto close = [&](bool kept, bool scored) {
    if (!open) return;
    std::vector<int>& c = cell(open->kicker, open->situation, open->kind);
    c[2] += kept ? 1 : 0;
    c[3] += open->on_target || scored ? 1 : 0;
    open.reset();
  };
  for (const Event& event : timeline) {
    switch (event.kind) {
      case Event::kTouch:
        if (open && (open->kicker != event.player || event.value == 1)) {
          close(std::string(side_of(open->kicker)) == side_of(event.player), false);
        }
        if (event.value == 1) {
          const Latest& decided = latest[static_cast<std::size_t>(event.player)];
          if (decided.kind >= 0) {
            ++cell(event.player, decided.situation, decided.kind)[1];
            open = Play{event.player, decided.situation, decided.kind, on_target(event.player, event.game_time_ms)};
          }
        }
        break;
      case Event::kGoal:
        if (open) {
          const bool ours = (open->kicker < per_team ? 0 : 1) == event.value;
          close(ours, ours);
        }
        break;
      case Event::kPlacement: close(false, false); break;
      case Event::kDecision:
        latest[static_cast<std::size_t>(event.player)] = {event.value, event.action_kind};
        // the goalie (uniform number 1) plays its own part and is not counted
        if (event.action_kind >= 0 && event.player % per_team != 0) ++cell(event.player, event.value, event.action_kind)[0];
        break;
    }
  }
  return counts;
}

class ProfileTest : public ::testing::TestWithParam<std::tuple<const char*, std::uint64_t>> {};

TEST_P(ProfileTest, TheStoredProfileIsWhatTheMatchRecordCountsAgain) {
  const auto [right, seed] = GetParam();
  simcore::MatchConfig config;
  config.referee.half_seconds = 120;
  simcore::RecordOptions options;
  options.record = true;
  const MatchOutput match = play_match(config, seed, agent::parse_team_spec("mrb"), agent::parse_team_spec(right),
                                       options);
  const nlohmann::json stats = match.result.to_json()["stats"];
  const Counts stored = stored_profile(stats);
  const Counts recounted = recounted_profile(*match.record);
  EXPECT_EQ(stored, recounted);

  // a profile with something in every count, and one for each team with a decision layer
  int decisions = 0, kicks = 0, kept = 0, on_target = 0, right_decisions = 0;
  for (const auto& [key, c] : stored) {
    decisions += c[0];
    kicks += c[1];
    kept += c[2];
    on_target += c[3];
    if (std::get<0>(key) == "right") right_decisions += c[0];
    EXPECT_LE(c[2], c[1]);
    EXPECT_LE(c[3], c[1]);
  }
  EXPECT_EQ(decisions, stats["left"]["decisions"].get<int>() + stats["right"]["decisions"].get<int>());
  EXPECT_GT(kicks, 10);
  // both judgements occur: against mrb (seed 11) three shots on target and no kick kept
  // (none of its 22 passes was completed); against simple and chaser both
  EXPECT_GT(on_target, 0);
  if (std::string(right) != "mrb") {
    EXPECT_GT(kept, 0);
  }
  EXPECT_EQ(right_decisions > 0, std::string(right) == "mrb");
}

// The record's skill column: the agent kicks only in the skills that call kick_to (kick,
// dribble, and the goalie's clearing), so every kick that took effect was taken under a
// latest decision of its kicker with one of those skills; and every skill is named.
TEST(MatchRecordTest, EveryKickIsTakenUnderAKickingSkill) {
  simcore::MatchConfig config;
  config.referee.half_seconds = 120;
  simcore::RecordOptions options;
  options.record = true;
  const MatchOutput match =
      play_match(config, 8, agent::parse_team_spec("mrb"), agent::parse_team_spec("mrb"), options);
  const nlohmann::json& record = *match.record;
  const std::vector<std::string> skills = record.at("skills").get<std::vector<std::string>>();
  const std::vector<std::string> columns = record.at("decision_columns").get<std::vector<std::string>>();
  const auto skill_column = static_cast<std::size_t>(std::find(columns.begin(), columns.end(), "skill") - columns.begin());
  ASSERT_LT(skill_column, columns.size());
  std::map<int, std::vector<std::pair<int, std::string>>> decisions;  // player -> (time_ms, skill)
  std::map<std::string, int> seen;
  for (const auto& row : record.at("decisions")) {
    const int skill = row.at(skill_column).get<int>();
    ASSERT_GE(skill, 0);
    ASSERT_LT(skill, static_cast<int>(skills.size()));
    decisions[row.at(1).get<int>()].push_back({row.at(0).get<int>(), skills[static_cast<std::size_t>(skill)]});
    ++seen[skills[static_cast<std::size_t>(skill)]];
  }
  int kicks = 0;
  for (const auto& row : record.at("touches")) {
    if (row.at(3).get<int>() != 1) continue;
    const int time_ms = row.at(0).get<int>();
    const auto& own = decisions[row.at(2).get<int>()];
    const auto latest = std::find_if(own.rbegin(), own.rend(), [&](const auto& d) { return d.first < time_ms; });
    ASSERT_NE(latest, own.rend()) << "a kick at " << time_ms << " ms before any decision of its kicker";
    EXPECT_TRUE(latest->second == "kick" || latest->second == "dribble" || latest->second == "goalie")
        << "a kick at " << time_ms << " ms under " << latest->second;
    ++kicks;
  }
  EXPECT_GT(kicks, 10);
  // the field players play several skills, not one
  EXPECT_GT(seen["kick"], 0);
  EXPECT_GT(seen["move_to"], 0);
  EXPECT_GT(seen["goalie"], 0);
}

INSTANTIATE_TEST_SUITE_P(Matches, ProfileTest,
                         ::testing::Values(std::make_tuple("mrb", std::uint64_t{11}),
                                           std::make_tuple("simple", std::uint64_t{8}),
                                           std::make_tuple("chaser", std::uint64_t{9})));

}  // namespace
}  // namespace teamtune::measure
