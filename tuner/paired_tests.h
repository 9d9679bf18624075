// Paired tests of two sets of weights on the matches both have played: the race's
// comparisons (docs/TUNING.md, "Racing"; the race itself is tuner/racing.h) and the
// held-out comparison of two validations. A block is one pass of the run's match plan on
// seeds of its own; two candidates' matches at the same position of the same block share
// seed, opponent and side (common random numbers), so their difference is free of what
// the seed alone decides, and a paired test needs far fewer matches than comparing two
// means would.
#pragma once

#include <map>
#include <optional>
#include <vector>

namespace teamtune::tuner {

// A candidate's per-match objective values, by block (in plan order within a block).
using BlockValues = std::map<int, std::vector<double>>;

struct Comparison {
  int blocks = 0;               // the blocks both have played
  int matches = 0;              // ... their matches
  double mean_difference = 0;   // a - b per match, over those matches
  double standard_error = 0;    // of the mean difference
  double upper_bound = 0;       // its one-sided upper confidence bound at the level
  bool worse = false;           // the bound is below 0: a is worse than b at the level
};

// a against b on their common blocks: the paired one-sided t test "a is worse" at
// `level` (e.g. 0.05). With fewer than two common matches nothing is worse.
Comparison compare(const BlockValues& a, const BlockValues& b, double level);

// The mean of a candidate's values over the blocks it has played.
double mean_of(const BlockValues& values);
int match_count(const BlockValues& values);

// The (1 - level) quantile of Student's t with `degrees` degrees of freedom.
double t_quantile(double level, int degrees);

// The held-out comparison of two sets of weights on the same matches (the demo's last
// line, docs/TUNING.md): the mean difference per match with its 95 % interval, whether
// it excludes 0, and — when it does not — how many matches a difference of this size
// would need for an interval that excludes 0 four times in five (80 % power at 5 %).
struct PairedDifference {
  int matches = 0;
  double mean = 0;
  double standard_error = 0;
  double low = 0;               // the 95 % interval
  double high = 0;
  bool significant = false;
  std::optional<int> matches_needed;
};
PairedDifference paired_difference(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace teamtune::tuner
