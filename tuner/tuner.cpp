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
#include "base/text.h"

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
        return want.situation + "." + want.goal + ": stored " + base::exact_text(have.value) + ", asked " + base::exact_text(want.value);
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

namespace {

// One session of a tuning run: open (or resume) it, answer the search's points — from the
// stored trials first (replay), then by playing new trials — validate, and finish. Every
// way out (the stopping rules, a signal, a second signal, a failure) leaves the run marked
// so that the same command resumes it.
class TuneSession {
 public:
  TuneSession(const TuneRequest& request, MatchExecutor& executor, Progress& progress, const StopRequests* stops);

  TuneOutcome run();

 private:
  // open or resume
  void refuse_other_settings() const;
  void load_stored_trials();
  TuneOutcome already_finished() const;
  void announce();
  // the search's points
  std::optional<double> evaluate(int number, std::span<const double> x);
  double replay(int number, const evaluator::Weights& weights);
  bool budget_used(int number);
  double play_trial(int number, const evaluator::Weights& weights);
  // record
  db::TrialRecord trial_record(int number, const evaluator::Weights& weights, const std::vector<MatchOutcome>& outcomes,
                               double wall, std::string& failure);
  void record_worker_failures(int number, const std::vector<MatchOutcome>& outcomes);
  void report_trial(int number, const db::TrialRecord& record, const std::string& failure, int matches, double wall);
  // validate and finish
  bool validate_at_end();
  std::vector<ValidationRequest> wanted_validations() const;
  SearchSpec search_spec() const;
  bool stop_requested() const { return stops_ != nullptr && stops_->count() > 0; }
  void fill_outcome();
  void mark(db::RunStatus status, const std::string& kind, const nlohmann::json& detail);
  TuneOutcome interrupted();
  TuneOutcome aborted();
  TuneOutcome finished();
  void mark_failed(const std::exception& error);

  const TuneRequest& request_;
  const RunConfig& config_;
  MatchExecutor& executor_;
  Progress& progress_;
  const StopRequests* stops_;
  const ParameterSpace space_;
  const nlohmann::json config_json_;
  const std::string file_;
  // the lock outlives the connections (declared first, destroyed last)
  std::optional<DatabaseLock> lock_;
  db::Writer writer_;
  db::Reader reader_;
  db::RunHandle run_;
  TuneOutcome outcome_;
  Best best_;
  std::vector<MatchSlot> plan_;
  double time_used_ = 0;  // s of trial wall time in all sessions, for --max-time
  Clock::time_point session_start_ = Clock::now();
  double session_trial_seconds_ = 0;
  int session_trials_ = 0;
  int session_matches_ = 0;
  int in_flight_ = 0;  // the trial being played, 0 between trials
  std::string stop_reason_;
};

// Takes the database's tuning lock (after the writer has opened, and so checked, the
// file) and passes the path on to the reader.
const std::filesystem::path& locked(std::optional<DatabaseLock>& lock, const std::filesystem::path& database) {
  lock.emplace(database);
  return database;
}

const RunConfig& checked(const TuneRequest& request) {
  const RunConfig& config = request.config;
  config.check();
  check_algorithm(config.algorithm, "--algorithm");
  if (needs_local_algorithm(config.algorithm)) check_algorithm(config.local_algorithm, "--local-algorithm");
  if (request.run_name.empty()) throw std::invalid_argument("--run: the run needs a name");
  return config;
}

TuneSession::TuneSession(const TuneRequest& request, MatchExecutor& executor, Progress& progress,
                         const StopRequests* stops)
    : request_(request),
      config_(checked(request)),
      executor_(executor),
      progress_(progress),
      stops_(stops),
      space_(config_.space()),
      config_json_(config_.to_json()),
      file_(request.database.string()),
      writer_(request.database),
      reader_(locked(lock_, request.database)) {
  refuse_other_settings();
  db::RunSpec spec;
  spec.name = request_.run_name;
  spec.algorithm = config_.algorithm;
  spec.seed = config_.seed;
  spec.seeds = config_.training_seeds();
  spec.config_json = config_json_.dump();
  spec.git_commit = git_commit();
  run_ = writer_.create_or_find_run(spec);
  outcome_.run_id = run_.id;
  load_stored_trials();
  plan_ = match_plan(config_.training_seeds(), static_cast<int>(config_.opponents.size()), config_.matches);
}

// the same name with other settings: say which
void TuneSession::refuse_other_settings() const {
  const auto existing = reader_.find_run(request_.run_name);
  if (!existing || existing->name != request_.run_name) return;
  const auto detail = reader_.run_detail(existing->id);
  const std::vector<std::string> differences =
      config_differences(nlohmann::json::parse(detail->config_json), config_json_);
  if (differences.empty()) return;
  std::string list;
  for (const std::string& difference : differences) list += (list.empty() ? "" : "; ") + difference;
  throw std::invalid_argument(file_ + ": run '" + request_.run_name + "' was started with other settings (" + list +
                              "); give the same settings to resume it, or another --run name");
}

void TuneSession::load_stored_trials() {
  for (const db::TrialSummary& trial : reader_.trials(run_.id, db::TrialOrder::kNumber)) {
    time_used_ += trial.wall_seconds;
    if (trial.status == db::TrialStatus::kFailed) ++outcome_.failed;
  }
}

TuneOutcome TuneSession::already_finished() const {
  TuneOutcome outcome = outcome_;
  outcome.end = TuneEnd::kAlreadyFinished;
  outcome.trials = run_.trial_count;
  if (const auto summary = reader_.find_run(std::to_string(run_.id))) {
    outcome.best_trial_id = summary->best_trial_id;
    outcome.best_number = summary->best_number;
    outcome.best_objective = summary->best_objective;
    outcome.best_standard_error = summary->best_standard_error;
  }
  return outcome;
}

void TuneSession::announce() {
  if (run_.created) {
    writer_.record_event(run_.id, "started",
                         nlohmann::json{{"dimension", space_.dimension()}, {"workers", executor_.parallelism()}}.dump());
    progress_.message("run '" + request_.run_name + "' started in " + file_ + ": " + config_.algorithm + " over " +
                      std::to_string(space_.dimension()) + " weights, " + std::to_string(config_.matches) +
                      " matches per trial");
    return;
  }
  writer_.set_run_status(run_.id, db::RunStatus::kRunning);
  writer_.record_event(run_.id, "resumed",
                       nlohmann::json{{"stored_trials", run_.trial_count},
                                      {"previous_status", db::to_string(run_.status)},
                                      {"workers", executor_.parallelism()}}
                           .dump());
  progress_.message("run '" + request_.run_name + "' resumed in " + file_ + ": replaying " +
                    std::to_string(run_.trial_count) + " stored trials");
}

std::optional<double> TuneSession::evaluate(int number, std::span<const double> x) {
  const evaluator::Weights weights = space_.weights(x);
  if (number <= run_.trial_count) return replay(number, weights);
  if (stop_requested() || budget_used(number)) return std::nullopt;
  return play_trial(number, weights);
}

// the stored trial answers, provided the search asks for exactly its point
double TuneSession::replay(int number, const evaluator::Weights& weights) {
  const auto trial = reader_.trial_by_number(run_.id, number);
  if (!trial) throw ReplayMismatch("trial " + std::to_string(number) + " is not stored");
  if (const auto difference = first_difference(trial->params, weights)) {
    throw ReplayMismatch("replay of run '" + request_.run_name + "' trial " + std::to_string(number) +
                         ": NLopt asks for another point than the stored one (" + *difference +
                         "); this build does not reproduce the run (it was started by git commit " +
                         existing_commit(reader_, run_.id) + ")");
  }
  best_.add(number, trial->summary.id, trial->summary.objective, trial->summary.standard_error);
  ++outcome_.replayed;
  progress_.replayed(outcome_.replayed, run_.trial_count);
  return trial->summary.objective ? *trial->summary.objective : failed_trial_value(best_.lowest);
}

bool TuneSession::budget_used(int number) {
  if (config_.stopping.max_evals && number > *config_.stopping.max_evals) {
    stop_reason_ = "max_evals";
    return true;
  }
  if (config_.stopping.max_time_seconds && time_used_ >= *config_.stopping.max_time_seconds) {
    stop_reason_ = "max_time";
    return true;
  }
  return false;
}

double TuneSession::play_trial(int number, const evaluator::Weights& weights) {
  in_flight_ = number;
  const std::vector<MatchTask> tasks = plan_tasks(plan_, config_.opponents, weights, "trial " + std::to_string(number));
  const auto start = Clock::now();
  const std::vector<MatchOutcome> outcomes = executor_.play(config_.match_config, tasks);
  const double wall = seconds_since(start);

  std::string failure;
  const db::TrialRecord record = trial_record(number, weights, outcomes, wall, failure);
  record_worker_failures(number, outcomes);
  const std::int64_t id = writer_.record_trial(run_.id, record);
  in_flight_ = 0;
  if (!failure.empty()) {
    ++outcome_.failed;
    writer_.record_event(run_.id, "trial_failed", nlohmann::json{{"trial", number}, {"reason", failure}}.dump());
  }
  best_.add(number, id, record.objective, record.standard_error);
  time_used_ += wall;
  session_trial_seconds_ += wall;
  ++session_trials_;
  session_matches_ += static_cast<int>(record.matches.size());
  report_trial(number, record, failure, static_cast<int>(tasks.size()), wall);
  return record.objective ? *record.objective : failed_trial_value(best_.lowest);
}

// The trial as it is stored: its weights, its matches in plan order and its objective —
// or, when a match failed twice, the reason and no matches (which ones finished
// depends on timing).
db::TrialRecord TuneSession::trial_record(int number, const evaluator::Weights& weights,
                                          const std::vector<MatchOutcome>& outcomes, double wall,
                                          std::string& failure) {
  db::TrialRecord record;
  record.number = number;
  record.params = trial_params(weights);
  record.wall_seconds = wall;
  std::vector<double> possession;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (outcomes[i].played) {
      const std::string& opponent = config_.opponents[static_cast<std::size_t>(plan_[i].opponent)].name;
      record.matches.push_back(match_row(plan_[i], opponent, *outcomes[i].played));
      possession.push_back(possession_difference(plan_[i], *outcomes[i].played));
    } else if (failure.empty() && !outcomes[i].failures.empty()) {
      failure = outcomes[i].failures.back() + " (after " + std::to_string(outcomes[i].failures.size()) + " attempts)";
    }
  }
  if (failure.empty() && record.matches.size() != outcomes.size()) failure = "not every match was played";
  if (failure.empty()) {
    const Score score = trial_score(record.matches, possession);
    record.objective = score.objective;
    record.standard_error = score.standard_error;
  } else {
    record.status = db::TrialStatus::kFailed;
    record.failure_reason = failure;
    record.matches.clear();
  }
  return record;
}

void TuneSession::record_worker_failures(int number, const std::vector<MatchOutcome>& outcomes) {
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    for (std::size_t attempt = 0; attempt < outcomes[i].failures.size(); ++attempt) {
      const bool retried = attempt + 1 < outcomes[i].failures.size() || outcomes[i].played.has_value();
      writer_.record_event(run_.id, "worker_failed",
                           nlohmann::json{{"trial", number},
                                          {"match", i + 1},
                                          {"seed", plan_[i].seed},
                                          {"attempt", attempt + 1},
                                          {"reason", outcomes[i].failures[attempt]},
                                          {"retried", retried}}
                               .dump());
    }
  }
}

void TuneSession::report_trial(int number, const db::TrialRecord& record, const std::string& failure, int matches,
                               double wall) {
  TrialProgress report;
  report.number = number;
  report.budget = config_.stopping.max_evals;
  report.objective = record.objective;
  report.standard_error = record.standard_error;
  report.failure = failure;
  report.best = best_.objective;
  report.best_number = best_.number;
  report.matches = matches;
  report.wall_seconds = wall;
  const double elapsed = seconds_since(session_start_);
  report.matches_per_second = elapsed > 0 ? session_matches_ / elapsed : 0;
  const double per_trial = session_trial_seconds_ / session_trials_;
  std::optional<double> eta;
  if (config_.stopping.max_evals) eta = per_trial * std::max(0, *config_.stopping.max_evals - number);
  if (config_.stopping.max_time_seconds) {
    const double left = std::max(0.0, *config_.stopping.max_time_seconds - time_used_);
    eta = eta ? std::min(*eta, left) : left;
  }
  report.eta_seconds = eta;
  progress_.trial(report);
}

// The best trial's weights, the default weights and the start (when it is not the
// default), each on the held-out seeds.
std::vector<ValidationRequest> TuneSession::wanted_validations() const {
  std::vector<ValidationRequest> wanted;
  if (best_.trial_id) {
    const auto trial = reader_.trial(*best_.trial_id);
    wanted.push_back({"best", weights_of(trial->params, config_, "trial " + std::to_string(*best_.trial_id)),
                      best_.trial_id, config_.validation_matches});
  }
  const evaluator::Weights& defaults = evaluator::Weights::defaults();
  wanted.push_back({"default", defaults, std::nullopt, config_.validation_matches});
  if (config_.start.values() != defaults.values() ||
      config_.start.settings().expected_utility != defaults.settings().expected_utility) {
    wanted.push_back({"start", config_.start, std::nullopt, config_.validation_matches});
  }
  return wanted;
}

// false when a signal came first
bool TuneSession::validate_at_end() {
  if (config_.validation_matches <= 0) return true;
  const std::vector<db::StoredValidation> done = reader_.validations(run_.id);
  for (const ValidationRequest& validation : wanted_validations()) {
    const bool stored_already = std::any_of(done.begin(), done.end(), [&](const db::StoredValidation& old) {
      return old.label == validation.label && old.trial_id == validation.trial_id &&
             static_cast<int>(old.matches.size()) == validation.matches;
    });
    if (stored_already) continue;
    if (stop_requested()) return false;
    progress_.message("validating '" + validation.label + "' on " + std::to_string(validation.matches) +
                      " held-out matches");
    try {
      outcome_.validations.push_back(validate(writer_, run_.id, config_, validation, executor_));
    } catch (const Aborted&) {
      throw;
    } catch (const std::runtime_error& e) {
      writer_.record_event(run_.id, "validation_failed",
                           nlohmann::json{{"label", validation.label}, {"reason", e.what()}}.dump());
      progress_.message(e.what());
    }
  }
  return true;
}

SearchSpec TuneSession::search_spec() const {
  SearchSpec search;
  search.algorithm = config_.algorithm;
  search.local_algorithm = config_.local_algorithm;
  search.seed = config_.seed;
  search.lower.assign(static_cast<std::size_t>(space_.dimension()), config_.lower);
  search.upper.assign(static_cast<std::size_t>(space_.dimension()), config_.upper);
  search.start = space_.start_point();
  search.initial_step = config_.initial_step;
  search.stopping = config_.stopping;
  return search;
}

void TuneSession::fill_outcome() {
  outcome_.trials = run_.trial_count + session_trials_;
  outcome_.best_trial_id = best_.trial_id;
  outcome_.best_objective = best_.objective;
  outcome_.best_standard_error = best_.standard_error;
  if (best_.trial_id) outcome_.best_number = best_.number;
}

void TuneSession::mark(db::RunStatus status, const std::string& kind, const nlohmann::json& detail) {
  writer_.record_event(run_.id, kind, detail.dump());
  writer_.set_run_status(run_.id, status);
}

// a first signal: the trial in flight was finished and stored
TuneOutcome TuneSession::interrupted() {
  outcome_.end = TuneEnd::kInterrupted;
  outcome_.signal = stops_->signal();
  fill_outcome();
  progress_.finish();
  mark(db::RunStatus::kInterrupted, "interrupted",
       {{"signal", signal_name(outcome_.signal)}, {"trials", outcome_.trials}, {"in_flight_trial_stored", true}});
  return outcome_;
}

// a second signal: the trial in flight was dropped
TuneOutcome TuneSession::aborted() {
  outcome_.end = TuneEnd::kAborted;
  outcome_.signal = stops_ != nullptr ? stops_->signal() : 0;
  fill_outcome();
  progress_.finish();
  mark(db::RunStatus::kInterrupted, "interrupted",
       {{"signal", signal_name(outcome_.signal)},
        {"trials", outcome_.trials},
        {"in_flight_trial_stored", false},
        {"dropped_trial", in_flight_}});
  return outcome_;
}

TuneOutcome TuneSession::finished() {
  mark(db::RunStatus::kFinished, "finished",
       {{"reason", outcome_.stop_reason},
        {"trials", outcome_.trials},
        {"best_trial", best_.trial_id ? nlohmann::json(*best_.trial_id) : nlohmann::json(nullptr)}});
  outcome_.end = TuneEnd::kFinished;
  return outcome_;
}

void TuneSession::mark_failed(const std::exception& error) {
  progress_.finish();
  try {
    mark(db::RunStatus::kFailed, dynamic_cast<const ReplayMismatch*>(&error) != nullptr ? "replay_mismatch" : "failed",
         {{"error", error.what()}});
  } catch (const std::exception&) {
    // the database itself failed; the first error is the one to report
  }
}

TuneOutcome TuneSession::run() {
  if (!run_.created && run_.status == db::RunStatus::kFinished) return already_finished();
  announce();
  try {
    const SearchEnd end =
        run_search(search_spec(), [this](int number, std::span<const double> x) { return evaluate(number, x); });
    if (outcome_.replayed < run_.trial_count) {
      throw ReplayMismatch("replay of run '" + request_.run_name + "': NLopt ended (" + end.nlopt_result + ") after " +
                           std::to_string(outcome_.replayed) + " of the " + std::to_string(run_.trial_count) +
                           " stored trials; this build does not reproduce the run");
    }
    if (stop_requested()) return interrupted();
    outcome_.stop_reason = stop_reason_.empty() ? end.nlopt_result : stop_reason_;
    fill_outcome();
    progress_.finish();
    if (!validate_at_end() || stop_requested()) return interrupted();
    return finished();
  } catch (const Aborted&) {
    return aborted();
  } catch (const std::exception& e) {
    mark_failed(e);
    throw;
  }
}

}  // namespace

TuneOutcome tune(const TuneRequest& request, MatchExecutor& executor, Progress& progress, const StopRequests* stops) {
  return TuneSession(request, executor, progress, stops).run();
}

}  // namespace teamtune::tuner
