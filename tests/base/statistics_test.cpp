#include "base/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace teamtune::base {
namespace {

TEST(Median, OddCountsTakeTheMiddleEvenCountsTheMeanOfTwoAndNoValuesZero) {
  EXPECT_EQ(median({3, 1, 2}), 2);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(median({7}), 7);
  EXPECT_EQ(median({}), 0);
  EXPECT_EQ(median({-1, 5, 5, 100}), 5) << "an outlier does not move it";
}

TEST(MeanAndSpread, TheTextbookFiguresOfASmallSample) {
  const std::vector<double> values{2, 4, 4, 4, 5, 5, 7, 9};  // mean 5, squared deviations 32
  EXPECT_EQ(mean(values), 5);
  EXPECT_DOUBLE_EQ(standard_deviation(values, 5), std::sqrt(32.0 / 7));
  EXPECT_DOUBLE_EQ(standard_error(values, 5), std::sqrt(32.0 / 7 / 8));
  const MeanAndError both = mean_and_standard_error(values);
  EXPECT_EQ(both.mean, 5);
  ASSERT_TRUE(both.standard_error.has_value());
  EXPECT_EQ(*both.standard_error, standard_error(values, 5));
}

TEST(MeanAndSpread, SumsRunInTheValuesOrder) {
  // 1e16 + 1 + 1 - 1e16 is 0 summed in this order (each 1 is lost), 2 summed otherwise
  const std::vector<double> values{1e16, 1, 1, -1e16};
  EXPECT_EQ(mean(values), 0);
  const std::vector<double> reordered{1, 1, 1e16, -1e16};
  EXPECT_EQ(mean(reordered), 0.5);
}

TEST(MeanAndSpread, OneValueHasNoSpreadAndNoneHasNoMean) {
  const std::vector<double> one{3.5};
  EXPECT_EQ(mean_and_standard_error(one).mean, 3.5);
  EXPECT_FALSE(mean_and_standard_error(one).standard_error.has_value());
  EXPECT_THROW(standard_error(one, 3.5), std::invalid_argument);
  EXPECT_THROW(standard_deviation(one, 3.5), std::invalid_argument);
  EXPECT_THROW(mean(std::vector<double>{}), std::invalid_argument);
  EXPECT_THROW(mean_and_standard_error(std::vector<double>{}), std::invalid_argument);
}

TEST(MeanBand, NinetyFivePercentIsOnePointNineSixStandardErrorsEitherSide) {
  const std::vector<double> values{1, 2, 3, 4};
  const Band band = mean_band(values);
  EXPECT_EQ(band.mean, 2.5);
  const double half = 1.96 * standard_error(values, 2.5);
  ASSERT_TRUE(band.low && band.high);
  EXPECT_EQ(*band.low, 2.5 - half);
  EXPECT_EQ(*band.high, 2.5 + half);

  const Band single = mean_band(std::vector<double>{7});
  EXPECT_EQ(single.mean, 7);
  EXPECT_FALSE(single.low || single.high);
  const Band none = mean_band(std::vector<double>{});
  EXPECT_EQ(none.mean, 0);
  EXPECT_FALSE(none.low || none.high);
}

}  // namespace
}  // namespace teamtune::base
