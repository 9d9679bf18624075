// A match's statistics (simcore/match_result.h): the summary the objective is made of,
// as the writer computes it, as its reader takes it back and as its inverse writes it.
#include "simcore/match_result.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace teamtune::simcore {
namespace {

MatchResult tallied() {
  MatchResult result;
  result.tally.play_on_seconds = 200;
  result.tally.teams[0].possession_seconds = 90;
  result.tally.teams[1].possession_seconds = 60;
  result.tally.teams[0].attacking_third_seconds = 50;
  result.tally.teams[1].attacking_third_seconds = 20;
  result.tally.teams[0].expected_goals = 1.25;
  result.tally.teams[1].expected_goals = 0.5;
  ShotAttempt on_target;
  on_target.on_target = true;
  ShotAttempt wide;
  result.tally.shot_attempts = {on_target, wide, on_target};
  result.tally.shot_attempts[2].team = Side::kRight;
  result.tally.shot_attempts.push_back(wide);
  return result;
}

TEST(MatchResultTest, TheSummaryIsWhatTheStatisticsSay) {
  const MatchResult result = tallied();
  const StatsSummary summary = result.stats_summary();
  EXPECT_EQ(summary.possession[0], 90.0 / 150);
  EXPECT_EQ(summary.possession[1], 60.0 / 150);
  EXPECT_EQ(summary.attacking_third[0], 50.0 / 200);
  EXPECT_EQ(summary.attacking_third[1], 20.0 / 200);
  EXPECT_EQ(summary.expected_goals[0], 1.25);
  EXPECT_EQ(summary.shots_on_target[0], 1);
  EXPECT_EQ(summary.shots_on_target[1], 1);

  const nlohmann::json stats = result.to_json()["stats"];
  EXPECT_EQ(stats["left"]["possession"], 90.0 / 150);
  EXPECT_EQ(stats["right"]["shots_on_target"], 1);
  EXPECT_EQ(stats["left"]["shot_attempts"], 3);
  EXPECT_EQ(stats["right"]["shot_attempts"], 1);

  const StatsSummary read = read_stats_summary(stats);
  EXPECT_EQ(read.possession, summary.possession);
  EXPECT_EQ(read.expected_goals, summary.expected_goals);
  EXPECT_EQ(read.attacking_third, summary.attacking_third);
  EXPECT_EQ(read.shots_on_target, summary.shots_on_target);
}

TEST(MatchResultTest, TheSummarysJsonIsTheWritersShapeAndReadsBack) {
  const MatchResult result = tallied();
  const nlohmann::json stats = result.to_json()["stats"];
  const nlohmann::json alone = stats_summary_json(result.stats_summary());
  ASSERT_EQ(alone.size(), 2U);
  for (const char* side : {"left", "right"}) {
    ASSERT_EQ(alone[side].size(), 4U) << side;
    for (const auto& [key, value] : alone[side].items()) {
      EXPECT_EQ(stats[side][key], value) << side << "." << key;
      EXPECT_EQ(stats[side][key].type(), value.type()) << side << "." << key << ": the same text when dumped";
    }
  }
  const StatsSummary back = read_stats_summary(alone);
  EXPECT_EQ(back.possession, result.stats_summary().possession);
  EXPECT_EQ(back.shots_on_target, result.stats_summary().shots_on_target);
}

TEST(MatchResultTest, AFigureMissingOrNotANumberIsAJsonError) {
  nlohmann::json stats = stats_summary_json(tallied().stats_summary());
  stats["right"].erase("attacking_third");
  EXPECT_THROW(read_stats_summary(stats), nlohmann::json::exception);
  stats = stats_summary_json(tallied().stats_summary());
  stats["left"]["expected_goals"] = "many";
  EXPECT_THROW(read_stats_summary(stats), nlohmann::json::exception);
  EXPECT_THROW(read_stats_summary(nlohmann::json::object()), nlohmann::json::exception);
}

}  // namespace
}  // namespace teamtune::simcore
