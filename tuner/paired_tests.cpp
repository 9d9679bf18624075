#include "tuner/paired_tests.h"

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <stdexcept>

#include "base/statistics.h"

namespace teamtune::tuner {
namespace {

struct MeanAndError {
  double mean = 0;
  double standard_error = 0;
};

// the per-match differences' mean and its standard error (0 with fewer than two)
MeanAndError mean_and_error(const std::vector<double>& values) {
  if (values.empty()) return {};
  const auto [mean, error] = base::mean_and_standard_error(values);
  return {mean, error.value_or(0)};
}

}  // namespace

double t_quantile(double level, int degrees) {
  if (!(level > 0 && level < 1) || degrees < 1) throw std::invalid_argument("t_quantile: bad level or degrees");
  return boost::math::quantile(boost::math::students_t(degrees), 1 - level);
}

Comparison compare(const BlockValues& a, const BlockValues& b, double level) {
  Comparison result;
  std::vector<double> differences;
  for (const auto& [block, values] : a) {
    const auto other = b.find(block);
    if (other == b.end()) continue;
    if (other->second.size() != values.size()) throw std::logic_error("compare: blocks of different sizes");
    ++result.blocks;
    for (std::size_t i = 0; i < values.size(); ++i) differences.push_back(values[i] - other->second[i]);
  }
  result.matches = static_cast<int>(differences.size());
  const MeanAndError d = mean_and_error(differences);
  result.mean_difference = d.mean;
  result.standard_error = d.standard_error;
  if (result.matches < 2) {
    result.upper_bound = d.mean;
    return result;
  }
  result.upper_bound = d.mean + t_quantile(level, result.matches - 1) * d.standard_error;
  // identical candidates (or ones that differ nowhere) are never worse
  result.worse = result.upper_bound < 0;
  return result;
}

double mean_of(const BlockValues& values) {
  double sum = 0;
  int count = 0;
  for (const auto& [block, block_values] : values) {
    for (const double v : block_values) {
      sum += v;
      ++count;
    }
  }
  return count > 0 ? sum / count : 0;
}

int match_count(const BlockValues& values) {
  int count = 0;
  for (const auto& [block, block_values] : values) count += static_cast<int>(block_values.size());
  return count;
}

PairedDifference paired_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) throw std::invalid_argument("paired_difference: needs two equal samples");
  std::vector<double> differences;
  for (std::size_t i = 0; i < a.size(); ++i) differences.push_back(a[i] - b[i]);
  const MeanAndError d = mean_and_error(differences);
  PairedDifference result;
  result.matches = static_cast<int>(a.size());
  result.mean = d.mean;
  result.standard_error = d.standard_error;
  const double t = t_quantile(0.025, result.matches - 1);
  result.low = d.mean - t * d.standard_error;
  result.high = d.mean + t * d.standard_error;
  result.significant = result.low > 0 || result.high < 0;
  if (!result.significant && d.mean != 0) {
    // n = ((z_0.975 + z_0.8) sd / |mean|)^2, with the per-match sd of the differences
    const boost::math::normal unit;
    const double z = boost::math::quantile(unit, 0.975) + boost::math::quantile(unit, 0.8);
    const double sd = d.standard_error * std::sqrt(static_cast<double>(result.matches));
    result.matches_needed = static_cast<int>(std::ceil(std::pow(z * sd / std::abs(d.mean), 2)));
  }
  return result;
}

}  // namespace teamtune::tuner
