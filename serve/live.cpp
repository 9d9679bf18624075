#include "serve/live.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "base/text.h"

namespace teamtune::serve {
namespace {

template <typename T>
nlohmann::ordered_json or_null(const std::optional<T>& value) {
  return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

}  // namespace

double epoch_seconds(std::string_view iso) {
  const std::optional<double> seconds = base::utc_epoch_seconds(iso);
  if (!seconds) {
    throw std::invalid_argument("'" + std::string(iso) + "': not a UTC time like 2026-12-14T17:21:04.123Z");
  }
  return *seconds;
}

LiveFigures live_figures(const db::RunSummary& run, const db::RunActivity& activity, const tuner::RunConfig* config,
                         double now) {
  LiveFigures live;
  live.state = std::string(db::to_string(run.status));
  // the current session: from the latest start or resume event (the run's start without one)
  const double session_start =
      epoch_seconds(activity.session_start.value_or(run.started_at));
  std::vector<double> times;  // finishing times of the latest trials of this session, oldest first
  for (const db::RunActivity::Finish& finish : activity.latest) {
    const double at = epoch_seconds(finish.finished_at);
    if (at >= session_start) times.push_back(at);
  }
  const double last_activity = times.empty() ? session_start : std::max(session_start, times.back());
  live.age_seconds = std::max(0.0, now - last_activity);

  // the longest wait between trials of this session, from its start
  double longest_gap = 0;
  double previous = session_start;
  for (const double at : times) {
    longest_gap = std::max(longest_gap, at - previous);
    previous = at;
  }
  live.stale_after_seconds = std::max(kStaleFloorSeconds, kStaleGapFactor * longest_gap);
  // The rate while trials play, in all sessions: a batch's trials share its wall time, so
  // the trials' seconds add up to the time spent playing (the stopping rule's count)
  if (activity.trial_seconds > 0) live.matches_per_second = static_cast<double>(activity.matches) / activity.trial_seconds;

  if (run.status != db::RunStatus::kRunning) return live;
  if (live.age_seconds > live.stale_after_seconds) {
    live.state = "stale";
    return live;
  }
  if (config == nullptr) return live;
  const tuner::StoppingRules& stopping = config->stopping;
  const auto consider = [&live](double seconds, const char* rule) {
    seconds = std::max(0.0, seconds);
    if (!live.eta_seconds || seconds < *live.eta_seconds) {
      live.eta_seconds = seconds;
      live.eta_rule = rule;
    }
  };
  if (stopping.max_evals && activity.trials > 0) {
    consider((*stopping.max_evals - activity.trials) * activity.trial_seconds / activity.trials, "max_evals");
  }
  if (stopping.max_matches && live.matches_per_second) {
    consider(static_cast<double>(*stopping.max_matches - activity.matches) / *live.matches_per_second, "max_matches");
  }
  if (stopping.max_time_seconds) consider(*stopping.max_time_seconds - activity.trial_seconds, "max_time");
  return live;
}

nlohmann::ordered_json run_row(const db::RunSummary& run, const db::RunActivity& activity, const LiveFigures& live) {
  return {{"id", run.id},
          {"name", run.name},
          {"algorithm", run.algorithm},
          {"status", db::to_string(run.status)},
          {"state", live.state},
          {"trials", run.trial_count},
          {"failed", run.failed_count},
          {"best_objective", or_null(run.best_objective)},
          {"best_standard_error", or_null(run.best_standard_error)},
          {"best_trial", or_null(run.best_number)},
          {"best_trial_id", or_null(run.best_trial_id)},
          {"chosen", run.chosen},
          {"started_at", run.started_at},
          {"last_trial_at", or_null(run.last_trial_at)},
          {"ended_at", or_null(run.ended_at)},
          {"matches", activity.matches},
          {"trial_seconds", activity.trial_seconds},
          {"matches_per_second", or_null(live.matches_per_second)},
          {"eta_seconds", or_null(live.eta_seconds)},
          {"eta_rule", or_null(live.eta_rule)},
          {"age_seconds", live.age_seconds},
          {"stale_after_seconds", live.stale_after_seconds}};
}

}  // namespace teamtune::serve
