// The paired tests of tuner/paired_tests.h on values with a known answer.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "tuner/paired_tests.h"

namespace teamtune::tuner {
namespace {

TEST(PairedTests, PairedDifferenceMatchesAHandComputation) {
  // differences 1, 0, 1, 1: mean 0.75, sd 0.5, se 0.25; t(0.975, 3) = 3.1824
  const PairedDifference d = paired_difference({1, 2, 3, 4}, {0, 2, 2, 3});
  EXPECT_EQ(d.matches, 4);
  EXPECT_DOUBLE_EQ(d.mean, 0.75);
  EXPECT_NEAR(d.standard_error, 0.25, 1e-12);
  EXPECT_NEAR(d.low, 0.75 - 3.182446 * 0.25, 1e-5);
  EXPECT_NEAR(d.high, 0.75 + 3.182446 * 0.25, 1e-5);
  EXPECT_FALSE(d.significant);
  // ((1.959964 + 0.841621) * 0.5 / 0.75)^2 = 3.49 -> 4
  ASSERT_TRUE(d.matches_needed.has_value());
  EXPECT_EQ(*d.matches_needed, 4);
}

TEST(PairedTests, PairedDifferenceIsSignificantWhenTheIntervalExcludesZero) {
  std::vector<double> a, b;
  for (int i = 0; i < 50; ++i) {
    b.push_back(i % 3);
    a.push_back(i % 3 + 0.5 + 0.1 * (i % 2));
  }
  const PairedDifference d = paired_difference(a, b);
  EXPECT_TRUE(d.significant);
  EXPECT_GT(d.low, 0);
  EXPECT_FALSE(d.matches_needed.has_value());
  EXPECT_THROW(paired_difference({1, 2}, {1}), std::invalid_argument);
}

TEST(PairedTests, CompareUsesOnlyTheBlocksBothPlayed) {
  const BlockValues a{{0, {0, 0, 0, 0}}, {1, {-9, -9, -9, -9}}};
  const BlockValues b{{0, {1, 1, 1, 1.5}}};
  const Comparison c = compare(a, b, 0.05);
  EXPECT_EQ(c.blocks, 1);
  EXPECT_EQ(c.matches, 4);
  EXPECT_DOUBLE_EQ(c.mean_difference, -1.125);
  EXPECT_TRUE(c.worse);
  // the same values are never worse, whatever the level
  EXPECT_FALSE(compare(a, a, 0.4).worse);
  EXPECT_THROW(compare(a, BlockValues{{0, {1, 2}}}, 0.05), std::logic_error);
}

TEST(PairedTests, CompareWithOneMatchDecidesNothing) {
  const Comparison c = compare(BlockValues{{0, {-5}}}, BlockValues{{0, {5}}}, 0.05);
  EXPECT_FALSE(c.worse);
}

}  // namespace
}  // namespace teamtune::tuner
