// What `teamtune serve` says about a run beyond what is stored: whether it is still being
// written, how fast it goes and when it will stop (docs/SERVE.md, "Runs").
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "db/records.h"
#include "tuner/run_config.h"

namespace teamtune::serve {

// A run stored as running whose latest trial (or start) is older than this is shown as
// stale: its tune was killed or lost its machine, since a running tune writes every
// trial. The time is the larger of a floor and a multiple of the longest gap between its
// latest trials, so a slow run (long matches, large generations) is not called stale too
// soon.
inline constexpr double kStaleFloorSeconds = 600;
inline constexpr double kStaleGapFactor = 3;

struct LiveFigures {
  // running, stale, interrupted, finished or failed
  std::string state;
  double age_seconds = 0;                     // since the latest trial, or the latest (re)start
  double stale_after_seconds = kStaleFloorSeconds;
  std::optional<double> matches_per_second;   // while its trials played, in all sessions
  std::optional<double> eta_seconds;          // until the first stopping rule is met; running only
  std::optional<std::string> eta_rule;        // which rule: max_evals, max_matches or max_time
};

// Seconds since the epoch of an ISO 8601 UTC time as the database stores it
// ("2026-12-14T17:21:04.123Z", the fraction optional).
// @throws std::invalid_argument quoting the text when it is not one.
double epoch_seconds(std::string_view iso);

// `config` null: the stored config could not be read (then no ETA).
LiveFigures live_figures(const db::RunSummary& run, const db::RunActivity& activity, const tuner::RunConfig* config,
                         double now_epoch_seconds);

// The run as the runs list and a run page's status line show it: the stored summary, the
// counters and the live figures.
nlohmann::ordered_json run_row(const db::RunSummary& run, const db::RunActivity& activity, const LiveFigures& live);

}  // namespace teamtune::serve
