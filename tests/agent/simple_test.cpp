// `simple` (the complete agent with rule-based decisions) against `chaser`, full
// matches on both sides. Slow.
#include <gtest/gtest.h>

#include <cmath>

#include "agent/team.h"
#include "simcore/match.h"

namespace teamtune::simcore {
namespace {

TEST(SimpleTeamTest, BeatsChaserOnBothSides) {
  const MatchConfig config;
  const agent::TeamSpec simple = agent::parse_team_spec("simple");
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  const int matches = 20;
  double sum = 0;
  double sum_sq = 0;
  for (int i = 0; i < matches; ++i) {
    const bool simple_left = i % 2 == 0;
    Match match(config, static_cast<std::uint64_t>(500 + i), simple_left ? simple : chaser, simple_left ? chaser : simple);
    const MatchResult result = match.run();
    const double difference = result.goal_difference(simple_left ? Side::kLeft : Side::kRight);
    sum += difference;
    sum_sq += difference * difference;
  }
  const double mean = sum / matches;
  const double se = std::sqrt((sum_sq / matches - mean * mean) / (matches - 1));
  RecordProperty("mean_goal_difference", std::to_string(mean));
  RecordProperty("standard_error", std::to_string(se));
  std::cout << "simple - chaser goal difference: " << mean << " +- " << se << " (SE, " << matches << " matches)\n";
  EXPECT_GT(mean - 2 * se, 0.0);
}

}  // namespace
}  // namespace teamtune::simcore
