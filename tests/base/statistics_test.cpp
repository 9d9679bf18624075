#include "base/statistics.h"

#include <gtest/gtest.h>

namespace teamtune::base {
namespace {

TEST(Median, OddCountsTakeTheMiddleEvenCountsTheMeanOfTwoAndNoValuesZero) {
  EXPECT_EQ(median({3, 1, 2}), 2);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(median({7}), 7);
  EXPECT_EQ(median({}), 0);
  EXPECT_EQ(median({-1, 5, 5, 100}), 5) << "an outlier does not move it";
}

}  // namespace
}  // namespace teamtune::base
