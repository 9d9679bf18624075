// What ends a tuning run's search (docs/TUNING.md, "Stopping, signals and failures"): the
// budget, which `tune --extend` may change, and the rules the search itself applies.
#pragma once

#include <cstdint>
#include <optional>

namespace teamtune::tuner {

struct StoppingRules {
  std::optional<int> max_evals;            // trials in all, replayed ones included
  std::optional<std::int64_t> max_matches; // matches of trials and races in all (the final race's reserved)
  std::optional<double> max_time_seconds;  // wall time of the run's trials in all sessions
  std::optional<double> stopval;           // stop once a trial's objective >= this
  std::optional<double> ftol_rel;          // NLopt's tolerances
  std::optional<double> ftol_abs;
  std::optional<double> xtol_rel;
  std::optional<double> xtol_abs;
};

// Every rule with its key in a run config's "stopping" section (docs/FILE-FORMATS.md), in
// that order, set or not: visit(key, rule, budget), where `budget` marks the rules of the
// budget (max_evals, max_matches, max_time_seconds). The one list of the rules' keys: the
// run config's binder, the budget's differences and the report's budget read it.
template <class Rules, class Visit>
void visit_stopping_rules(Rules& rules, Visit&& visit) {
  visit("max_evals", rules.max_evals, true);
  visit("max_matches", rules.max_matches, true);
  visit("max_time_seconds", rules.max_time_seconds, true);
  visit("stopval", rules.stopval, false);
  visit("ftol_rel", rules.ftol_rel, false);
  visit("ftol_abs", rules.ftol_abs, false);
  visit("xtol_rel", rules.xtol_rel, false);
  visit("xtol_abs", rules.xtol_abs, false);
}

}  // namespace teamtune::tuner
