#include "reports/importance.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace teamtune::reports {
namespace {

// 1-based ranks, ties sharing the mean of the ranks they span
std::vector<double> ranks(std::span<const double> values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&values](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> rank(values.size());
  for (std::size_t start = 0; start < order.size();) {
    std::size_t end = start + 1;
    while (end < order.size() && values[order[end]] == values[order[start]]) ++end;
    const double mean_rank = 0.5 * static_cast<double>(start + end - 1) + 1.0;
    for (std::size_t k = start; k < end; ++k) rank[order[k]] = mean_rank;
    start = end;
  }
  return rank;
}

}  // namespace

std::optional<double> spearman(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size() || x.size() < 3) return std::nullopt;
  const std::vector<double> rx = ranks(x);
  const std::vector<double> ry = ranks(y);
  const double n = static_cast<double>(x.size());
  const double mean = (n + 1) / 2;  // the mean of any tie-averaged ranking
  double sxy = 0;
  double sxx = 0;
  double syy = 0;
  for (std::size_t i = 0; i < rx.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (sxx <= 0 || syy <= 0) return std::nullopt;
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
}

ImportanceResult parameter_importance(const std::vector<std::pair<std::string, std::string>>& names,
                                      const std::vector<std::vector<double>>& weights,
                                      std::span<const double> objectives) {
  ImportanceResult result;
  result.trials = static_cast<int>(objectives.size());
  result.threshold = objectives.size() > 1 ? 1.96 / std::sqrt(static_cast<double>(objectives.size() - 1)) : 1.0;
  result.parameters.reserve(names.size());
  for (std::size_t p = 0; p < names.size(); ++p) {
    ParameterImportance parameter;
    parameter.situation = names[p].first;
    parameter.goal = names[p].second;
    // trials without this weight (NaN) are left out of its correlation
    std::vector<double> values;
    std::vector<double> paired;
    for (std::size_t t = 0; t < weights[p].size() && t < objectives.size(); ++t) {
      if (std::isnan(weights[p][t])) continue;
      values.push_back(weights[p][t]);
      paired.push_back(objectives[t]);
    }
    if (!values.empty()) {
      const auto [low, high] = std::minmax_element(values.begin(), values.end());
      parameter.min = *low;
      parameter.max = *high;
    }
    parameter.rho = spearman(values, paired);
    result.parameters.push_back(std::move(parameter));
  }
  return result;
}

}  // namespace teamtune::reports
