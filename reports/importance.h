// Parameter importance of a run (docs/REPORTS.md, "Parameter importance"): how strongly
// each weight is associated with the objective over the run's trials.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace teamtune::reports {

// Spearman's rank correlation of x and y (average ranks for ties, then Pearson's r of
// the ranks), in [-1, 1]; absent when either has no spread or the sizes differ or are < 3.
std::optional<double> spearman(std::span<const double> x, std::span<const double> y);

struct ParameterImportance {
  std::string situation;
  std::string goal;
  std::optional<double> rho;  // Spearman's rho of the weight against the objective; absent when not varied
  double min = 0;             // the weight's range over the trials
  double max = 0;
};

struct ImportanceResult {
  int trials = 0;         // ok trials the correlations are taken over
  double threshold = 0;   // |rho| above which it differs from 0 at about the 5 % level (1.96 / sqrt(n - 1))
  std::vector<ParameterImportance> parameters;  // in the order given
};

// `weights[p][t]`: parameter p's value in trial t (NaN: the trial lacks it, and is left
// out of that parameter's correlation); `objectives[t]`: trial t's objective (ok trials
// only). `names[p]`: (situation, goal).
ImportanceResult parameter_importance(const std::vector<std::pair<std::string, std::string>>& names,
                                      const std::vector<std::vector<double>>& weights,
                                      std::span<const double> objectives);

}  // namespace teamtune::reports
