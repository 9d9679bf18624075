#include "base/statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace teamtune::base {
namespace {

// S / (n - 1): the sample variance about `mean`
double sample_variance(std::span<const double> values, double mean) {
  if (values.size() < 2) throw std::invalid_argument("a spread needs two values or more");
  double squares = 0;
  for (const double v : values) squares += (v - mean) * (v - mean);
  return squares / (static_cast<double>(values.size()) - 1);
}

}  // namespace

double mean(std::span<const double> values) {
  if (values.empty()) throw std::invalid_argument("no values to average");
  double sum = 0;
  for (const double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

double standard_deviation(std::span<const double> values, double mean) {
  return std::sqrt(sample_variance(values, mean));
}

double standard_error(std::span<const double> values, double mean) {
  return std::sqrt(sample_variance(values, mean) / static_cast<double>(values.size()));
}

MeanAndError mean_and_standard_error(std::span<const double> values) {
  MeanAndError result{mean(values), std::nullopt};
  if (values.size() >= 2) result.standard_error = standard_error(values, result.mean);
  return result;
}

Band mean_band(std::span<const double> values) {
  Band band;
  if (values.empty()) return band;
  band.mean = mean(values);
  if (values.size() < 2) return band;
  const double half = 1.96 * standard_error(values, band.mean);
  band.low = band.mean - half;
  band.high = band.mean + half;
  return band;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace teamtune::base
