// The chaser is a fair reference team (slow: full matches).
#include <gtest/gtest.h>

#include <cmath>

#include "agent/team.h"
#include "simcore/match.h"

namespace teamtune::simcore {
namespace {

TEST(ChaserTest, ScoresAtLeastThreeGoalsPerFullMatchAgainstIdle) {
  const MatchConfig config;
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  const agent::TeamSpec idle = agent::parse_team_spec("idle");
  const int matches = 6;
  int goals = 0;
  for (int seed = 1; seed <= matches; ++seed) {
    // chaser on both sides
    const bool chaser_left = seed % 2 == 1;
    Match match(config, static_cast<std::uint64_t>(seed), chaser_left ? chaser : idle, chaser_left ? idle : chaser);
    const MatchResult result = match.run();
    goals += result.score[chaser_left ? 0 : 1];
    EXPECT_EQ(result.score[chaser_left ? 1 : 0], 0) << "idle never scores";
  }
  EXPECT_GE(static_cast<double>(goals) / matches, 3.0);
}

TEST(ChaserTest, ChaserAgainstChaserScoresAndHasNoSideBias) {
  const MatchConfig config;
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  const int matches = 20;
  int not_goalless = 0;
  double sum = 0;
  double sum_sq = 0;
  for (int seed = 1; seed <= matches; ++seed) {
    Match match(config, static_cast<std::uint64_t>(seed), chaser, chaser);
    const MatchResult result = match.run();
    if (result.score[0] + result.score[1] > 0) ++not_goalless;
    const double difference = result.score[0] - result.score[1];
    sum += difference;
    sum_sq += difference * difference;
  }
  EXPECT_GT(not_goalless, matches / 2);
  const double mean = sum / matches;
  const double standard_error = std::sqrt((sum_sq / matches - mean * mean) / (matches - 1));
  EXPECT_LT(std::abs(mean), 2.5 * standard_error + 1e-9) << "mean left-right goal difference " << mean;
}

}  // namespace
}  // namespace teamtune::simcore
