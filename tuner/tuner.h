// The coordinator of a tuning run (docs/TUNING.md): the search (NLopt, CMA-ES, a sweep's
// grid or a screen's design) asks for points, each point is a trial of K matches on the
// executor, each trial is committed with all its matches in one transaction (the
// coordinator is the database's only writer), and a run that was stopped for any reason
// is resumed by replay: the search is re-created from the stored config and every point
// it asks for is answered from the stored trial of the same number, after checking that
// the point is bit-identical, until it asks for new ones.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/field_error.h"
#include "execution/match_executor.h"
#include "process/progress.h"
#include "tuner/run_config.h"
#include "process/signals.h"
#include "tuner/validation.h"

namespace teamtune::tuner {

struct TuneRequest {
  std::filesystem::path database;
  std::string run_name;
  RunConfig config;
  // The stored run may have another budget (max_evals, max_matches, max_time_seconds),
  // not below what it has used: it is given this one and goes on, finished or not
  // (docs/TUNING.md, "Extending a run").
  bool extend = false;
};

enum class TuneEnd {
  kFinished,         // the stopping rules ended the search; validations done
  kAlreadyFinished,  // the run was finished before; nothing was done
  kInterrupted,      // a signal: the trial in flight was finished and stored
  kAborted,          // a second signal: the trial in flight was dropped
};

struct TuneOutcome {
  TuneEnd end = TuneEnd::kFinished;
  int signal = 0;                   // for kInterrupted, kAborted
  std::int64_t run_id = 0;
  int trials = 0;                   // stored in all
  int replayed = 0;                 // of which answered from the database this time
  int failed = 0;                   // failed trials in all
  std::string stop_reason;          // e.g. "max_evals", "max_time", the search's "FTOL_REACHED" (SearchEnd::reason)
  std::optional<std::int64_t> best_trial_id;
  std::optional<int> best_number;
  std::optional<double> best_objective;
  std::optional<double> best_standard_error;
  std::vector<ValidationResult> validations;  // made this time
};

// The stored trials do not match what the search asks for now (another build, or a changed
// database): the run cannot be resumed by this binary.
class ReplayMismatch : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A run whose first kTrialsBeforeGivingUp trials all failed stops there rather than spend
// its whole budget on failures (a match config the physics cannot integrate, a timeout
// shorter than a match): the run is marked failed, and the command exits 1.
inline constexpr int kTrialsBeforeGivingUp = 3;
class EveryTrialFailed : public base::Failure {
 public:
  using base::Failure::Failure;
};

// The value the search is given for a failed trial: 1 below the lowest objective of the ok
// trials before it (-1 when there is none), so a failure never looks good and never
// puts a far-off value into a local model.
double failed_trial_value(const std::optional<double>& lowest_objective);

// Runs (or resumes) the run `request.run_name` in `request.database`.
// @throws std::invalid_argument for bad settings, a run of that name with other
// settings (naming them), or a database another process is tuning.
// @throws ReplayMismatch when a stored trial differs from the point asked for.
// @throws EveryTrialFailed when the run's first trials all failed.
TuneOutcome tune(const TuneRequest& request, execution::MatchExecutor& executor, process::Progress& progress, const process::StopRequests* stops);

}  // namespace teamtune::tuner
