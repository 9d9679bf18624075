// The determinism contract (docs/DETERMINISM.md).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include <nlohmann/json.hpp>

#include "agent/team.h"
#include "simcore/match.h"
#include "simcore/random.h"

namespace teamtune::simcore {
namespace {

MatchResult play(std::uint64_t seed, double half_seconds, const std::string& left = "chaser",
                 const std::string& right = "chaser") {
  MatchConfig config;
  config.referee.half_seconds = half_seconds;
  Match match(config, seed, agent::parse_team_spec(left), agent::parse_team_spec(right));
  return match.run();
}

nlohmann::json without_wall_time(const MatchResult& result) {
  nlohmann::json j = result.to_json();
  j.erase("wall_seconds");
  return j;
}

TEST(DeterminismTest, SameSeedTwiceInOneProcessIsBitIdentical) {
  const MatchResult a = play(7, 30);
  const MatchResult b = play(7, 30);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.hash_checkpoints, b.hash_checkpoints);
  EXPECT_EQ(without_wall_time(a), without_wall_time(b));
}

TEST(DeterminismTest, DifferentSeedsDiffer) {
  const MatchResult a = play(7, 30);
  const MatchResult b = play(8, 30);
  EXPECT_NE(a.hash, b.hash);
  // already the first second differs (coin toss, noise, calibration)
  EXPECT_NE(a.hash_checkpoints.at(0), b.hash_checkpoints.at(0));
}

TEST(DeterminismTest, InterleavedMatchesInOneThreadDoNotDisturbEachOther) {
  const MatchResult alone = play(3, 10);
  MatchConfig config;
  config.referee.half_seconds = 10;
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  Match first(config, 3, chaser, chaser);
  Match second(config, 4, chaser, chaser);
  while (!first.finished()) {
    first.step();
    second.step();
  }
  EXPECT_EQ(first.result().hash, alone.hash);
}

// A reference scenario whose hash is a constant: it changes only with a deliberate
// change of physics, referee, perception or the chaser, and the commit says why.
TEST(DeterminismTest, ReferenceScenarioHash) {
  const MatchResult result = play(42, 20);
  EXPECT_EQ(hash_hex(result.hash), "66677e8ea897a0d4") << "score " << result.score[0] << "-" << result.score[1];
}

TEST(RandomTest, StreamsAreReproducibleAndIndependent) {
  Random a(derive_seed(1, 2));
  Random b(derive_seed(1, 2));
  Random c(derive_seed(1, 3));
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
}

TEST(RandomTest, DistributionsHaveTheirMoments) {
  Random random(99);
  const int n = 200000;
  double sum = 0;
  double sum_sq = 0;
  double uniform_sum = 0;
  for (int i = 0; i < n; ++i) {
    const double x = random.normal(2.0, 3.0);
    sum += x;
    sum_sq += x * x;
    const double u = random.uniform(-1, 1);
    ASSERT_GE(u, -1.0);
    ASSERT_LT(u, 1.0);
    uniform_sum += u;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 2.0, 4 * 3.0 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 3.0, 0.02);
  EXPECT_NEAR(uniform_sum / n, 0.0, 4 * 0.577 / std::sqrt(n));
}

// The ziggurat's layers, wedges and tail: the shares beyond 1, 2, 3 and 4 sigma are those
// of the normal law (two-sided tail probabilities), each within 4 binomial SE.
TEST(RandomTest, NormalVariatesHaveNormalTails) {
  Random random(derive_seed(5, 6));
  const int n = 2000000;
  std::array<int, 4> beyond{};
  for (int i = 0; i < n; ++i) {
    const double x = std::abs(random.normal());
    for (int k = 0; k < 4; ++k) beyond[k] += x > k + 1 ? 1 : 0;
  }
  const std::array<double, 4> expected{0.31731050786, 0.04550026390, 0.00269979606, 0.00006334248};
  for (int k = 0; k < 4; ++k) {
    const double p = expected[k];
    EXPECT_NEAR(static_cast<double>(beyond[k]) / n, p, 4 * std::sqrt(p * (1 - p) / n)) << "beyond " << k + 1 << " sigma";
  }
}

}  // namespace
}  // namespace teamtune::simcore
