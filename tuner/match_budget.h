// --max-matches as a tuning run goes (docs/TUNING.md, "Racing"): the matches of its trials
// and race blocks so far, counted alike in every session (replayed trials and stored
// blocks too), so that the budget stops a resumed run where it would have stopped the
// uninterrupted one.
#pragma once

#include <cstdint>
#include <optional>

namespace teamtune::tuner {

struct MatchBudget {
  std::optional<std::int64_t> limit;     // stopping.max_matches; none: no budget
  std::int64_t final_race_reserve = 0;   // the final race's matches, which trials and training blocks leave to it
  std::int64_t used = 0;

  // Whether `matches` more fit; only the final race may use its reserve.
  bool fits(std::int64_t matches, bool final_race = false) const {
    return !limit || used + matches <= *limit - (final_race ? 0 : final_race_reserve);
  }
};

}  // namespace teamtune::tuner
