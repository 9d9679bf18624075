// Owned random streams: reproducible, independent, with the moments and tails of their laws.
#include "base/random.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace teamtune::base {
namespace {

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
}  // namespace teamtune::base
