#include "tuner/tuner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>

#include "db/reader.h"
#include "db/writer.h"
#include "tuner/database_lock.h"
#include "tuner/git_commit.h"
#include "tuner/objective.h"
#include "tuner/search.h"
#include "tuner/text.h"

namespace teamtune::tuner {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct Best {
  std::optional<double> objective;
  std::optional<double> standard_error;
  std::optional<std::int64_t> trial_id;
  int number = 0;
  std::optional<double> lowest;  // the lowest ok objective, for failed_trial_value

  void add(int trial_number, std::int64_t id, const std::optional<double>& value, const std::optional<double>& se) {
    if (!value) return;
    if (!objective || *value > *objective) {
      objective = value;
      standard_error = se;
      trial_id = id;
      number = trial_number;
    }
    if (!lowest || *value < *lowest) lowest = value;
  }
};

// Bit-identical weights, or the first difference.
std::optional<std::string> first_difference(const std::vector<db::TrialParam>& stored, const evaluator::Weights& asked) {
  const std::vector<db::TrialParam> now = trial_params(asked);
  std::size_t matched = 0;
  for (const db::TrialParam& want : now) {
    for (const db::TrialParam& have : stored) {
      if (have.situation != want.situation || have.goal != want.goal) continue;
      ++matched;
      if (std::memcmp(&have.value, &want.value, sizeof(double)) != 0) {
        return want.situation + "." + want.goal + ": stored " + exact_text(have.value) + ", asked " + exact_text(want.value);
      }
    }
  }
  if (matched != now.size() || stored.size() != now.size()) return std::string("the stored trial has other weights");
  return std::nullopt;
}

std::string existing_commit(const db::Reader& reader, std::int64_t run_id) {
  const auto run = reader.find_run(std::to_string(run_id));
  return run && !run->git_commit.empty() ? run->git_commit : "unknown";
}

}  // namespace

double failed_trial_value(const std::optional<double>& lowest_objective) {
  return lowest_objective ? *lowest_objective - 1 : -1;
}

TuneOutcome tune(const TuneRequest& request, MatchExecutor& executor, Progress& progress, const StopRequests* stops) {
  const RunConfig& config = request.config;
  config.validate();
  check_algorithm(config.algorithm, "--algorithm");
  if (needs_local_algorithm(config.algorithm)) check_algorithm(config.local_algorithm, "--local-algorithm");
  if (request.run_name.empty()) throw std::invalid_argument("--run: the run needs a name");
  const ParameterSpace space = config.space();
  const nlohmann::json config_json = config.to_json();
  const std::string file = request.database.string();

  // the lock outlives the connections (declared first, destroyed last)
  std::optional<DatabaseLock> lock;
  db::Writer writer(request.database);
  lock.emplace(request.database);
  db::Reader reader(request.database);

  // the same name with other settings: say which
  if (const auto existing = reader.find_run(request.run_name); existing && existing->name == request.run_name) {
    const auto detail = reader.run_detail(existing->id);
    const std::vector<std::string> differences =
        config_differences(nlohmann::json::parse(detail->config_json), config_json);
    if (!differences.empty()) {
      std::string list;
      for (const std::string& difference : differences) list += (list.empty() ? "" : "; ") + difference;
      throw std::invalid_argument(file + ": run '" + request.run_name + "' was started with other settings (" + list +
                                  "); give the same settings to resume it, or another --run name");
    }
  }
  db::RunSpec spec;
  spec.name = request.run_name;
  spec.algorithm = config.algorithm;
  spec.seed = config.seed;
  spec.seeds = config.training_seeds();
  spec.config_json = config_json.dump();
  spec.git_commit = git_commit();
  const db::RunHandle run = writer.create_or_find_run(spec);

  TuneOutcome outcome;
  outcome.run_id = run.id;
  const int stored = run.trial_count;
  Best best;
  double time_used = 0;  // s of trial wall time in all sessions, for --max-time
  for (const db::TrialSummary& trial : reader.trials(run.id, db::TrialOrder::kNumber)) {
    time_used += trial.wall_seconds;
    if (trial.status == db::TrialStatus::kFailed) ++outcome.failed;
  }
  if (!run.created && run.status == db::RunStatus::kFinished) {
    const auto summary = reader.find_run(std::to_string(run.id));
    outcome.end = TuneEnd::kAlreadyFinished;
    outcome.trials = stored;
    if (summary) {
      outcome.best_trial_id = summary->best_trial_id;
      outcome.best_number = summary->best_number;
      outcome.best_objective = summary->best_objective;
      outcome.best_standard_error = summary->best_standard_error;
    }
    return outcome;
  }

  const auto mark = [&](db::RunStatus status, const std::string& kind, const nlohmann::json& detail) {
    writer.record_event(run.id, kind, detail.dump());
    writer.set_run_status(run.id, status);
  };
  if (run.created) {
    writer.record_event(run.id, "started",
                        nlohmann::json{{"dimension", space.dimension()}, {"workers", executor.parallelism()}}.dump());
    progress.message("run '" + request.run_name + "' started in " + file + ": " + config.algorithm + " over " +
                     std::to_string(space.dimension()) + " weights, " + std::to_string(config.matches) +
                     " matches per trial");
  } else {
    writer.set_run_status(run.id, db::RunStatus::kRunning);
    writer.record_event(run.id, "resumed",
                        nlohmann::json{{"stored_trials", stored},
                                       {"previous_status", db::to_string(run.status)},
                                       {"workers", executor.parallelism()}}
                            .dump());
    progress.message("run '" + request.run_name + "' resumed in " + file + ": replaying " + std::to_string(stored) +
                     " stored trials");
  }

  const std::vector<MatchSlot> plan =
      match_plan(config.training_seeds(), static_cast<int>(config.opponents.size()), config.matches);
  const auto session_start = Clock::now();
  double session_trial_seconds = 0;
  int session_trials = 0;
  int session_matches = 0;
  int in_flight = 0;
  std::string stop_reason;

  const PointFunction evaluate = [&](int number, std::span<const double> x) -> std::optional<double> {
    const evaluator::Weights weights = space.weights(x);
    if (number <= stored) {
      // replay: the stored trial answers, provided NLopt asks for exactly its point
      const auto trial = reader.trial_by_number(run.id, number);
      if (!trial) throw ReplayMismatch("trial " + std::to_string(number) + " is not stored");
      if (const auto difference = first_difference(trial->params, weights)) {
        throw ReplayMismatch("replay of run '" + request.run_name + "' trial " + std::to_string(number) +
                             ": NLopt asks for another point than the stored one (" + *difference +
                             "); this build does not reproduce the run (it was started by git commit " +
                             existing_commit(reader, run.id) + ")");
      }
      best.add(number, trial->summary.id, trial->summary.objective, trial->summary.standard_error);
      ++outcome.replayed;
      progress.replayed(outcome.replayed, stored);
      return trial->summary.objective ? *trial->summary.objective : failed_trial_value(best.lowest);
    }
    if (stops != nullptr && stops->count() > 0) return std::nullopt;
    if (config.stopping.max_evals && number > *config.stopping.max_evals) {
      stop_reason = "max_evals";
      return std::nullopt;
    }
    if (config.stopping.max_time_seconds && time_used >= *config.stopping.max_time_seconds) {
      stop_reason = "max_time";
      return std::nullopt;
    }

    // a new trial
    in_flight = number;
    const std::vector<MatchTask> tasks = plan_tasks(plan, config.opponents, weights, "trial " + std::to_string(number));
    const auto start = Clock::now();
    const std::vector<MatchOutcome> outcomes = executor.play(config.match_config, tasks);
    const double wall = seconds_since(start);

    db::TrialRecord record;
    record.number = number;
    record.params = trial_params(weights);
    record.wall_seconds = wall;
    std::vector<double> possession;
    std::string failure;
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      for (std::size_t attempt = 0; attempt < outcomes[i].failures.size(); ++attempt) {
        const bool retried = attempt + 1 < outcomes[i].failures.size() || outcomes[i].played.has_value();
        writer.record_event(run.id, "worker_failed",
                            nlohmann::json{{"trial", number},
                                           {"match", i + 1},
                                           {"seed", plan[i].seed},
                                           {"attempt", attempt + 1},
                                           {"reason", outcomes[i].failures[attempt]},
                                           {"retried", retried}}
                                .dump());
      }
      if (outcomes[i].played) {
        record.matches.push_back(match_row(plan[i], config.opponents[static_cast<std::size_t>(plan[i].opponent)].name,
                                           *outcomes[i].played));
        possession.push_back(possession_difference(plan[i], *outcomes[i].played));
      } else if (failure.empty() && !outcomes[i].failures.empty()) {
        failure = outcomes[i].failures.back() + " (after " + std::to_string(outcomes[i].failures.size()) + " attempts)";
      }
    }
    if (failure.empty() && record.matches.size() != tasks.size()) failure = "not every match was played";
    std::optional<double> value;
    if (failure.empty()) {
      const Score score = trial_score(record.matches, possession);
      record.objective = score.objective;
      record.standard_error = score.standard_error;
      value = score.objective;
    } else {
      // a failed trial keeps no matches: which ones finished depends on timing
      record.status = db::TrialStatus::kFailed;
      record.failure_reason = failure;
      record.matches.clear();
      ++outcome.failed;
    }
    const std::int64_t id = writer.record_trial(run.id, record);
    in_flight = 0;
    if (!value) writer.record_event(run.id, "trial_failed", nlohmann::json{{"trial", number}, {"reason", failure}}.dump());
    best.add(number, id, record.objective, record.standard_error);
    time_used += wall;
    session_trial_seconds += wall;
    ++session_trials;
    session_matches += static_cast<int>(record.matches.size());

    TrialProgress report;
    report.number = number;
    report.budget = config.stopping.max_evals;
    report.objective = record.objective;
    report.standard_error = record.standard_error;
    report.failure = failure;
    report.best = best.objective;
    report.best_number = best.number;
    report.matches = static_cast<int>(tasks.size());
    report.wall_seconds = wall;
    const double elapsed = seconds_since(session_start);
    report.matches_per_second = elapsed > 0 ? session_matches / elapsed : 0;
    const double per_trial = session_trial_seconds / session_trials;
    std::optional<double> eta;
    if (config.stopping.max_evals) eta = per_trial * std::max(0, *config.stopping.max_evals - number);
    if (config.stopping.max_time_seconds) {
      const double left = std::max(0.0, *config.stopping.max_time_seconds - time_used);
      eta = eta ? std::min(*eta, left) : left;
    }
    report.eta_seconds = eta;
    progress.trial(report);
    return value ? *value : failed_trial_value(best.lowest);
  };

  SearchSpec search;
  search.algorithm = config.algorithm;
  search.local_algorithm = config.local_algorithm;
  search.seed = config.seed;
  search.lower.assign(static_cast<std::size_t>(space.dimension()), config.lower);
  search.upper.assign(static_cast<std::size_t>(space.dimension()), config.upper);
  search.start = space.start_point();
  search.initial_step = config.initial_step;
  search.stopping = config.stopping;

  const auto finish_outcome = [&] {
    outcome.trials = stored + session_trials;
    outcome.best_trial_id = best.trial_id;
    outcome.best_objective = best.objective;
    outcome.best_standard_error = best.standard_error;
    if (best.trial_id) outcome.best_number = best.number;
  };
  const auto interrupted = [&] {
    outcome.end = TuneEnd::kInterrupted;
    outcome.signal = stops->signal();
    finish_outcome();
    progress.finish();
    mark(db::RunStatus::kInterrupted, "interrupted",
         {{"signal", signal_name(outcome.signal)}, {"trials", outcome.trials}, {"in_flight_trial_stored", true}});
  };
  try {
    const SearchEnd end = run_search(search, evaluate);
    if (outcome.replayed < stored) {
      throw ReplayMismatch("replay of run '" + request.run_name + "': NLopt ended (" + end.nlopt_result + ") after " +
                           std::to_string(outcome.replayed) + " of the " + std::to_string(stored) +
                           " stored trials; this build does not reproduce the run");
    }
    if (stops != nullptr && stops->count() > 0) {
      interrupted();
      return outcome;
    }
    outcome.stop_reason = stop_reason.empty() ? end.nlopt_result : stop_reason;
    finish_outcome();
    progress.finish();

    // held-out validation of the best trial and the default weights
    if (config.validation_matches > 0) {
      std::vector<ValidationRequest> wanted;
      if (best.trial_id) {
        const auto trial = reader.trial(*best.trial_id);
        wanted.push_back({"best", weights_of(trial->params, config, "trial " + std::to_string(*best.trial_id)),
                          best.trial_id, config.validation_matches});
      }
      wanted.push_back({"default", evaluator::Weights::defaults(), std::nullopt, config.validation_matches});
      if (config.start.values() != evaluator::Weights::defaults().values() ||
          config.start.settings().expected_utility != evaluator::Weights::defaults().settings().expected_utility) {
        wanted.push_back({"start", config.start, std::nullopt, config.validation_matches});
      }
      const std::vector<db::StoredValidation> done = reader.validations(run.id);
      for (const ValidationRequest& validation : wanted) {
        bool stored_already = false;
        for (const db::StoredValidation& old : done) {
          stored_already = stored_already || (old.label == validation.label && old.trial_id == validation.trial_id &&
                                              static_cast<int>(old.matches.size()) == validation.matches);
        }
        if (stored_already) continue;
        if (stops != nullptr && stops->count() > 0) {
          interrupted();
          return outcome;
        }
        progress.message("validating '" + validation.label + "' on " + std::to_string(validation.matches) +
                         " held-out matches");
        try {
          outcome.validations.push_back(validate(writer, run.id, config, validation, executor));
        } catch (const Aborted&) {
          throw;
        } catch (const std::runtime_error& e) {
          writer.record_event(run.id, "validation_failed", nlohmann::json{{"label", validation.label}, {"reason", e.what()}}.dump());
          progress.message(e.what());
        }
      }
    }
    if (stops != nullptr && stops->count() > 0) {
      interrupted();
      return outcome;
    }
    mark(db::RunStatus::kFinished, "finished",
         {{"reason", outcome.stop_reason},
          {"trials", outcome.trials},
          {"best_trial", best.trial_id ? nlohmann::json(*best.trial_id) : nlohmann::json(nullptr)}});
    outcome.end = TuneEnd::kFinished;
    return outcome;
  } catch (const Aborted&) {
    outcome.end = TuneEnd::kAborted;
    outcome.signal = stops != nullptr ? stops->signal() : 0;
    finish_outcome();
    progress.finish();
    mark(db::RunStatus::kInterrupted, "interrupted",
         {{"signal", signal_name(outcome.signal)},
          {"trials", outcome.trials},
          {"in_flight_trial_stored", false},
          {"dropped_trial", in_flight}});
    return outcome;
  } catch (const std::exception& e) {
    progress.finish();
    try {
      mark(db::RunStatus::kFailed, dynamic_cast<const ReplayMismatch*>(&e) != nullptr ? "replay_mismatch" : "failed",
           {{"error", e.what()}});
    } catch (const std::exception&) {
      // the database itself failed; the first error is the one to report
    }
    throw;
  }
}

}  // namespace teamtune::tuner
