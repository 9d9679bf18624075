// Small summaries of samples that several layers report: means, spreads, medians. Sums
// run in the values' order, so a summary of the same values is the same to the bit
// wherever it is taken.
#pragma once

#include <optional>
#include <span>
#include <vector>

namespace teamtune::base {

// The arithmetic mean. @throws std::invalid_argument for no values.
double mean(std::span<const double> values);

// About `mean` (the values' own): the sample standard deviation, sqrt(S / (n - 1)), and
// the standard error of the mean, sqrt(S / (n - 1) / n), where S is the sum of squared
// deviations. @throws std::invalid_argument for fewer than two values.
double standard_deviation(std::span<const double> values, double mean);
double standard_error(std::span<const double> values, double mean);

struct MeanAndError {
  double mean = 0;
  std::optional<double> standard_error;  // none for one value
};
// @throws std::invalid_argument for no values.
MeanAndError mean_and_standard_error(std::span<const double> values);

// A mean with its 95 % interval: 1.96 standard errors either side (none for one value).
struct Band {
  double mean = 0;
  std::optional<double> low;
  std::optional<double> high;
};
// No values: a mean of 0 and no interval.
Band mean_band(std::span<const double> values);

// The median (the mean of the middle two for an even count); 0 for no values, which
// summaries print as "none happened" rather than carry a NaN into JSON.
double median(std::vector<double> values);

}  // namespace teamtune::base
