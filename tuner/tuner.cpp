#include "tuner/tuner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "base/field_error.h"
#include "base/files.h"
#include "base/text.h"
#include "db/reader.h"
#include "db/writer.h"
#include "process/database_lock.h"
#include "process/git_commit.h"
#include "tuner/match_budget.h"
#include "tuner/match_plan.h"
#include "tuner/objective.h"
#include "tuner/run_flags.h"
#include "tuner/run_race.h"
#include "tuner/search.h"
#include "tuner/stored_run.h"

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

// What this session has played, for the progress line's rate and time left.
struct SessionCounts {
  Clock::time_point start = Clock::now();
  double trial_seconds = 0;
  int trials = 0;
  int matches = 0;
};

// One session of a tuning run: open (or resume) it, answer the search's points — from the
// stored trials first (replay), then by playing new trials — validate, and finish. Every
// way out (the stopping rules, a signal, a second signal, a failure) leaves the run marked
// so that the same command resumes it.
class TuneSession final {
 public:
  TuneSession(const TuneRequest& request, execution::MatchExecutor& executor, process::Progress& progress, const process::StopRequests* stops);

  TuneOutcome run();

 private:
  // open or resume
  // The stored config of a run of this name (as stored), after checking it has these settings.
  std::optional<std::string> stored_config();
  void extend_budget();
  void load_stored_trials();
  TuneOutcome already_finished() const;
  void announce();
  // the search's points
  std::optional<std::vector<double>> evaluate(int first, const std::vector<std::vector<double>>& points);
  double replay(int number, const evaluator::Weights& weights);
  bool budget_used(int last_number, int trials);
  void give_up_if_every_trial_failed() const;
  std::vector<double> play_trials(int first, const std::vector<evaluator::Weights>& weights);
  double store_trial(int number, const evaluator::Weights& weights, const std::vector<execution::MatchOutcome>& outcomes,
                     double wall);
  // record
  db::TrialRecord trial_record(int number, const evaluator::Weights& weights, const std::vector<execution::MatchOutcome>& outcomes,
                               double wall, std::string& failure);
  void record_worker_failures(int number, const std::vector<execution::MatchOutcome>& outcomes);
  void report_trial(int number, const db::TrialRecord& record, const std::string& failure, double wall);
  // the final race's winner as the run's best
  void final_race();
  // validate and finish
  bool validate_at_end();
  std::vector<ValidationRequest> wanted_validations() const;
  SearchEnd search();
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
  execution::MatchExecutor& executor_;
  process::Progress& progress_;
  const process::StopRequests* stops_;
  const std::optional<ParameterSpace> space_;  // a search's (a sweep has its grid instead)
  const nlohmann::json config_json_;
  const std::string file_;
  // the lock outlives the connections (declared first, destroyed last)
  std::optional<process::DatabaseLock> lock_;
  db::Writer writer_;
  db::Reader reader_;
  db::RunHandle run_;
  const std::vector<MatchSlot> plan_;
  TuneOutcome outcome_;
  Best best_;
  MatchBudget budget_;
  double time_used_ = 0;  // s of trial wall time in all sessions, for --max-time
  SessionCounts session_;
  int in_flight_ = 0;  // the trial being played, 0 between trials
  bool said_idle_ = false;  // whether the progress said that a batch leaves workers idle
  std::string stop_reason_;
  std::string last_failure_;  // why the last trial of this session that failed did
  std::vector<std::string> budget_changes_;  // --extend: the budget's differences from the stored run
  std::optional<RunRace> race_;
};

// Takes the database's tuning lock (after the writer has opened, and so checked, the
// file) and passes the path on to the reader.
const std::filesystem::path& locked(std::optional<process::DatabaseLock>& lock, const std::filesystem::path& database) {
  lock.emplace(database);
  return database;
}

const RunConfig& checked(const TuneRequest& request) {
  const RunConfig& config = request.config;
  config.check();
  if (request.run_name.empty()) throw std::invalid_argument(std::string(kRunFlag) + ": the run needs a name");
  base::check_plain_name(kRunFlag, request.run_name, "run name");
  return config;
}

TuneSession::TuneSession(const TuneRequest& request, execution::MatchExecutor& executor, process::Progress& progress,
                         const process::StopRequests* stops)
    : request_(request),
      config_(checked(request)),
      executor_(executor),
      progress_(progress),
      stops_(stops),
      space_(config_.is_sweep() ? std::nullopt : std::optional<ParameterSpace>(config_.space())),
      config_json_(config_.to_json()),
      file_(request.database.string()),
      writer_(request.database),
      reader_(locked(lock_, request.database)),
      plan_(match_plan(config_.training_seeds(), static_cast<int>(config_.opponents.size()), config_.matches)),
      budget_{config_.stopping.max_matches, final_race_reserve(config_), 0} {
  const std::optional<std::string> stored = stored_config();
  db::RunSpec spec;
  spec.name = request_.run_name;
  spec.algorithm = config_.algorithm;
  spec.seed = config_.seed;
  spec.seeds = config_.training_seeds();
  // a stored run is found by its config as stored (the writer compares the text), in
  // whichever version of the format it was written
  spec.config_json = stored ? *stored : config_json_.dump();
  spec.git_commit = process::git_commit();
  run_ = writer_.create_or_find_run(spec);
  outcome_.run_id = run_.id;
  load_stored_trials();
  if (!budget_changes_.empty()) extend_budget();
  if (config_.race) race_.emplace(config_, RaceDatabase{writer_, reader_, run_.id, file_}, executor_, progress_, stops_, budget_);
}

// The budget: what --extend may change in a stored run's config.
bool is_budget_difference(const std::string& difference) {
  bool budget = false;
  const StoppingRules rules;
  visit_stopping_rules(rules, [&](const char* key, const auto& /*rule*/, bool of_budget) {
    budget = budget || (of_budget && difference.rfind("stopping." + std::string(key) + ":", 0) == 0);
  });
  return budget;
}

// The same name with other settings is refused, naming them; with --extend the budget
// may differ (budget_changes_). The stored config is read as this teamtune reads it (an
// earlier version's too) and compared in today's form.
std::optional<std::string> TuneSession::stored_config() {
  const auto existing = reader_.find_run(request_.run_name);
  if (!existing || existing->name != request_.run_name) {
    if (request_.extend) {
      throw std::invalid_argument(file_ + ": " + kExtendFlag + ": there is no run '" + request_.run_name + "' to extend");
    }
    return std::nullopt;
  }
  const auto detail = reader_.run_detail(existing->id);
  const std::string source = file_ + ": run '" + request_.run_name + "': runs.config_json";
  const nlohmann::json stored = RunConfig::from_json(base::parse_json_text(detail->config_json, source), source).to_json();
  std::vector<std::string> differences = config_differences(stored, config_json_, std::numeric_limits<std::size_t>::max());
  const auto budget_end = std::stable_partition(differences.begin(), differences.end(), is_budget_difference);
  const bool budget_only = budget_end == differences.end();
  if (differences.empty()) return detail->config_json;
  if (budget_only && request_.extend) {
    budget_changes_ = differences;
    return detail->config_json;
  }
  const auto shown_from = budget_only ? differences.begin() : budget_end;
  std::string list;
  for (auto it = shown_from; it != differences.end() && it - shown_from < 6; ++it) list += (list.empty() ? "" : "; ") + *it;
  if (differences.end() - shown_from > 6) list += "; and " + std::to_string(differences.end() - shown_from - 6) + " more";
  throw std::invalid_argument(file_ + ": run '" + request_.run_name + "' was started with other settings (" + list +
                              "); give the same settings to resume it" +
                              (budget_only ? std::string(", or add ") + kExtendFlag + " to give it this budget" : "") +
                              ", or another " + kRunFlag + " name");
}

// --extend: the new budget must leave room for what the run has stored, and a raced
// run's final race has already chosen among its trials.
void TuneSession::extend_budget() {
  std::string changes;
  for (const std::string& change : budget_changes_) changes += (changes.empty() ? "" : "; ") + change;
  const auto refuse = [&](const std::string& why) {
    throw std::invalid_argument(file_ + ": run '" + request_.run_name + "': " + kExtendFlag + " (" + changes + "): " + why);
  };
  if (config_.race) refuse("a raced run cannot be extended: its final race has chosen among the trials it had");
  const StoppingRules& stopping = config_.stopping;
  if (stopping.max_evals && *stopping.max_evals < run_.trial_count) {
    refuse("the run has " + std::to_string(run_.trial_count) + " trials stored, more than " + kMaxEvalsFlag);
  }
  const std::int64_t matches = static_cast<std::int64_t>(run_.trial_count) * config_.matches;
  if (stopping.max_matches && *stopping.max_matches < matches) {
    refuse("the run has played " + std::to_string(matches) + " trial matches, more than " + kMaxMatchesFlag);
  }
  writer_.set_run_config(run_.id, config_json_.dump());
  writer_.record_event(run_.id, "extended", nlohmann::json{{"changes", budget_changes_}}.dump());
  progress_.message("run '" + request_.run_name + "' extended: " + changes);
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
    const int dimension = space_ ? space_->dimension() : static_cast<int>(config_.sweep.size());
    writer_.record_event(run_.id, "started",
                         nlohmann::json{{"dimension", dimension}, {"workers", executor_.parallelism()}}.dump());
    if (config_.is_sweep()) {
      std::string axes;
      for (const SweepAxis& axis : config_.sweep) {
        axes += (axes.empty() ? "" : " x ") + weight_name(axis.situation, axis.goal) + " (" +
                std::to_string(axis.values.size()) + " values)";
      }
      progress_.message("sweep '" + request_.run_name + "' started in " + file_ + ": " + axes + ", " +
                        std::to_string(config_.sweep_points().size()) + " points of " + std::to_string(config_.matches) +
                        " matches");
      return;
    }
    if (config_.is_screen()) {
      progress_.message("screen '" + request_.run_name + "' started in " + file_ + ": " +
                        std::to_string(config_.screen->trajectories) + " Morris trajectories over " +
                        std::to_string(dimension) + " weights, " + std::to_string(*config_.stopping.max_evals) +
                        " points of " + std::to_string(config_.matches) + " matches");
      return;
    }
    progress_.message("run '" + request_.run_name + "' started in " + file_ + ": " + config_.algorithm + " over " +
                      std::to_string(dimension) + " weights, " + std::to_string(config_.matches) +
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

// The points of one batch (NLopt's one point, CMA-ES's generation): the stored trials
// answer first; the others are played as one batch of matches, stored in number order
// and then raced in number order — as they would be had the run never stopped.
std::optional<std::vector<double>> TuneSession::evaluate(int first, const std::vector<std::vector<double>>& points) {
  std::vector<double> values;
  std::vector<evaluator::Weights> fresh;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const int number = first + static_cast<int>(i);
    const evaluator::Weights weights = space_ ? space_->weights(points[i]) : config_.sweep_weights(points[i]);
    if (number <= run_.trial_count) {
      values.push_back(replay(number, weights));
    } else {
      fresh.push_back(weights);
    }
  }
  const int first_fresh = first + static_cast<int>(values.size());
  if (!fresh.empty()) {
    if (stop_requested() || budget_used(first_fresh + static_cast<int>(fresh.size()) - 1, static_cast<int>(fresh.size()))) {
      return std::nullopt;
    }
    const std::vector<double> played = play_trials(first_fresh, fresh);
    values.insert(values.end(), played.begin(), played.end());
    give_up_if_every_trial_failed();
  }
  if (race_) {
    try {
      race_->challenge(first, static_cast<int>(points.size()));
    } catch (const RaceStopped&) {
      return std::nullopt;  // the trials are stored; their race goes on when the run resumes
    }
  }
  return values;
}

// the stored trial answers, provided the search asks for exactly its point
double TuneSession::replay(int number, const evaluator::Weights& weights) {
  const auto trial = reader_.trial_by_number(run_.id, number);
  if (!trial) throw ReplayMismatch("trial " + std::to_string(number) + " is not stored");
  if (const auto difference = first_difference(trial->params, weights)) {
    throw ReplayMismatch("replay of run '" + request_.run_name + "' trial " + std::to_string(number) +
                         ": the search asks for another point than the stored one (" + *difference +
                         "); this build does not reproduce the run (it was started by git commit " +
                         existing_commit(reader_, run_.id) + ")");
  }
  best_.add(number, trial->summary.id, trial->summary.objective, trial->summary.standard_error);
  budget_.used += config_.matches;
  ++outcome_.replayed;
  progress_.replayed(outcome_.replayed, run_.trial_count);
  return trial->summary.objective ? *trial->summary.objective : failed_trial_value(best_.lowest);
}

void TuneSession::give_up_if_every_trial_failed() const {
  const int stored = run_.trial_count + session_.trials;
  if (stored < kTrialsBeforeGivingUp || outcome_.failed < stored) return;
  throw EveryTrialFailed("run '" + request_.run_name + "' in " + file_ + ": its first " + std::to_string(stored) +
                         " trials all failed, so it stops here" +
                         (last_failure_.empty() ? "" : " (the last: " + base::shortened(last_failure_, 300) + ")"));
}

// whether the budget stops the search before trials ..last_number (`trials` of them)
bool TuneSession::budget_used(int last_number, int trials) {
  if (config_.stopping.max_evals && last_number > *config_.stopping.max_evals) {
    stop_reason_ = "max_evals";
    return true;
  }
  if (!budget_.fits(static_cast<std::int64_t>(trials) * config_.matches)) {
    stop_reason_ = "max_matches";
    return true;
  }
  if (config_.stopping.max_time_seconds && time_used_ >= *config_.stopping.max_time_seconds) {
    stop_reason_ = "max_time";
    return true;
  }
  return false;
}

// All their matches as one batch (a failed match ends only its own trial), then each
// stored in number order. A batch's wall time is shared out equally among its trials.
std::vector<double> TuneSession::play_trials(int first, const std::vector<evaluator::Weights>& weights) {
  in_flight_ = first;
  std::vector<execution::MatchTask> tasks;
  for (std::size_t j = 0; j < weights.size(); ++j) {
    const int number = first + static_cast<int>(j);
    for (execution::MatchTask& task : plan_tasks(plan_, config_.opponents, weights[j], "trial " + std::to_string(number))) {
      task.group = static_cast<int>(j);
      tasks.push_back(std::move(task));
    }
  }
  if (!said_idle_ && static_cast<int>(tasks.size()) < executor_.parallelism()) {
    said_idle_ = true;
    progress_.message("a batch has " + std::to_string(tasks.size()) + " matches for " +
                      std::to_string(executor_.parallelism()) + " workers, so " +
                      std::to_string(executor_.parallelism() - static_cast<int>(tasks.size())) +
                      " of them wait (more " + kMatchesFlag + ", or " + kCmaesAlgorithm + " with a " + kPopulationFlag +
                      ", keep all busy)");
  }
  const auto start = Clock::now();
  const std::vector<execution::MatchOutcome> outcomes = executor_.play(config_.match_config, tasks);
  const double wall = seconds_since(start) / static_cast<double>(weights.size());
  std::vector<double> values;
  for (std::size_t j = 0; j < weights.size(); ++j) {
    const auto begin = outcomes.begin() + static_cast<std::ptrdiff_t>(j * plan_.size());
    const std::vector<execution::MatchOutcome> own(begin, begin + static_cast<std::ptrdiff_t>(plan_.size()));
    values.push_back(store_trial(first + static_cast<int>(j), weights[j], own, wall));
  }
  in_flight_ = 0;
  return values;
}

double TuneSession::store_trial(int number, const evaluator::Weights& weights, const std::vector<execution::MatchOutcome>& outcomes,
                                double wall) {
  in_flight_ = number;
  std::string failure;
  const db::TrialRecord record = trial_record(number, weights, outcomes, wall, failure);
  record_worker_failures(number, outcomes);
  const std::int64_t id = writer_.record_trial(run_.id, record);
  budget_.used += config_.matches;
  if (!failure.empty()) {
    ++outcome_.failed;
    last_failure_ = failure;
    writer_.record_event(run_.id, "trial_failed", nlohmann::json{{"trial", number}, {"reason", failure}}.dump());
  }
  best_.add(number, id, record.objective, record.standard_error);
  time_used_ += wall;
  session_.trial_seconds += wall;
  ++session_.trials;
  session_.matches += static_cast<int>(record.matches.size());
  report_trial(number, record, failure, wall);
  return record.objective ? *record.objective : failed_trial_value(best_.lowest);
}

// The trial as it is stored: its weights, its matches in plan order and its objective —
// or, when a match failed twice, the reason and no matches (which ones finished
// depends on timing).
db::TrialRecord TuneSession::trial_record(int number, const evaluator::Weights& weights,
                                          const std::vector<execution::MatchOutcome>& outcomes, double wall,
                                          std::string& failure) {
  db::TrialRecord record;
  record.number = number;
  record.params = trial_params(weights);
  record.wall_seconds = wall;
  std::vector<MatchTerms> terms;
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (outcomes[i].played) {
      const std::string& opponent = config_.opponents[static_cast<std::size_t>(plan_[i].opponent)].name;
      record.matches.push_back(match_row(plan_[i], opponent, *outcomes[i].played));
      terms.push_back(match_terms(plan_[i], *outcomes[i].played, config_.matches));
    } else if (failure.empty() && !outcomes[i].failures.empty()) {
      failure = outcomes[i].failures.back() + " (after " + std::to_string(outcomes[i].failures.size()) + " attempts)";
    }
  }
  if (failure.empty() && record.matches.size() != outcomes.size()) failure = "not every match was played";
  if (failure.empty()) {
    const Score score = trial_score(config_.objective, terms);
    record.objective = score.objective;
    record.standard_error = score.standard_error;
    record.terms_json = terms_json(score.term_means).dump();
  } else {
    record.status = db::TrialStatus::kFailed;
    record.failure_reason = failure;
    record.matches.clear();
  }
  return record;
}

void TuneSession::record_worker_failures(int number, const std::vector<execution::MatchOutcome>& outcomes) {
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

void TuneSession::report_trial(int number, const db::TrialRecord& record, const std::string& failure, double wall) {
  process::TrialProgress report;
  report.number = number;
  report.budget = config_.stopping.max_evals;
  report.objective = record.objective;
  report.standard_error = record.standard_error;
  report.failure = failure;
  report.best = best_.objective;
  report.best_number = best_.number;
  report.matches = static_cast<int>(record.matches.size());
  report.wall_seconds = wall;
  const double elapsed = seconds_since(session_.start);
  report.matches_per_second = elapsed > 0 ? session_.matches / elapsed : 0;
  const double per_trial = session_.trial_seconds / session_.trials;
  std::optional<double> eta;
  if (config_.stopping.max_evals) eta = per_trial * std::max(0, *config_.stopping.max_evals - number);
  if (config_.stopping.max_time_seconds) {
    const double left = std::max(0.0, *config_.stopping.max_time_seconds - time_used_);
    eta = eta ? std::min(*eta, left) : left;
  }
  report.eta_seconds = eta;
  progress_.trial(report);
}

// The final race chooses the run's best among the incumbent and the best trials.
void TuneSession::final_race() {
  const std::optional<db::TrialDetail> winner = race_->final_race();
  if (!winner) return;
  best_.trial_id = winner->summary.id;
  best_.number = winner->summary.number;
  best_.objective = winner->summary.objective;
  best_.standard_error = winner->summary.standard_error;
}

// The best trial's weights, the default weights and the start (when it is not the
// default), each on the held-out seeds.
std::vector<ValidationRequest> TuneSession::wanted_validations() const {
  std::vector<ValidationRequest> wanted;
  if (best_.trial_id) {
    const auto trial = reader_.trial(*best_.trial_id);
    wanted.push_back({"best", weights_of(trial->params, config_, "trial " + std::to_string(*best_.trial_id)),
                      best_.trial_id, config_.validation_matches, nullptr});
  }
  const evaluator::Weights& defaults = evaluator::Weights::defaults();
  wanted.push_back({"default", defaults, std::nullopt, config_.validation_matches, nullptr});
  if (config_.start.values() != defaults.values() ||
      config_.start.settings().expected_utility != defaults.settings().expected_utility) {
    wanted.push_back({"start", config_.start, std::nullopt, config_.validation_matches, nullptr});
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
    } catch (const execution::Aborted&) {
      throw;
    } catch (const std::runtime_error& e) {
      writer_.record_event(run_.id, "validation_failed",
                           nlohmann::json{{"label", validation.label}, {"reason", e.what()}}.dump());
      progress_.message(e.what());
    }
  }
  return true;
}

// NLopt asks for one point at a time, CMA-ES for a generation at a time; a sweep's grid
// and a screen's design go in batches of as many points as keep every worker busy (one, when a point has at
// least as many matches as there are workers), so that a kill loses little
SearchEnd TuneSession::search() {
  if (config_.is_sweep() || config_.is_screen()) {
    const std::vector<std::vector<double>> points = config_.is_sweep() ? config_.sweep_points() : config_.screen_points();
    const std::size_t batch = std::max<std::size_t>(
        1, static_cast<std::size_t>((executor_.parallelism() + config_.matches - 1) / config_.matches));
    SearchEnd end;
    end.reason = "ALL_POINTS_PLAYED";
    for (std::size_t first = 0; first < points.size(); first += batch) {
      const std::vector<std::vector<double>> part(points.begin() + static_cast<std::ptrdiff_t>(first),
                                                  points.begin() + static_cast<std::ptrdiff_t>(std::min(points.size(), first + batch)));
      if (!evaluate(static_cast<int>(first) + 1, part)) {
        end.stopped = true;
        end.reason = "FORCED_STOP";
        return end;
      }
      end.evaluations += static_cast<int>(part.size());
    }
    return end;
  }
  if (is_population_algorithm(config_.algorithm)) {
    return run_population_search(search_spec(), [this](int first, const std::vector<std::vector<double>>& points) {
      return evaluate(first, points);
    });
  }
  return run_search(search_spec(), [this](int number, std::span<const double> x) -> std::optional<double> {
    const auto values = evaluate(number, {std::vector<double>(x.begin(), x.end())});
    if (!values) return std::nullopt;
    return values->front();
  });
}

SearchSpec TuneSession::search_spec() const {
  SearchSpec search;
  search.algorithm = config_.algorithm;
  search.local_algorithm = config_.local_algorithm;
  search.seed = config_.seed;
  search.lower.assign(static_cast<std::size_t>(space_->dimension()), config_.lower);
  search.upper.assign(static_cast<std::size_t>(space_->dimension()), config_.upper);
  search.start = space_->start_point();
  search.initial_step = config_.initial_step;
  search.population = config_.population;
  // the race chooses among evaluated points: let it meet CMA-ES's own estimates too
  search.recombination_points = config_.race.has_value();
  search.stopping = config_.stopping;
  return search;
}

void TuneSession::fill_outcome() {
  outcome_.trials = run_.trial_count + session_.trials;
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
       {{"signal", process::signal_name(outcome_.signal)}, {"trials", outcome_.trials}, {"in_flight_trial_stored", true}});
  return outcome_;
}

// a second signal: the trial in flight was dropped
TuneOutcome TuneSession::aborted() {
  outcome_.end = TuneEnd::kAborted;
  outcome_.signal = stops_ != nullptr ? stops_->signal() : 0;
  fill_outcome();
  progress_.finish();
  mark(db::RunStatus::kInterrupted, "interrupted",
       {{"signal", process::signal_name(outcome_.signal)},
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
  if (!run_.created && run_.status == db::RunStatus::kFinished && budget_changes_.empty()) return already_finished();
  announce();
  try {
    const SearchEnd end = search();
    if (outcome_.replayed < run_.trial_count) {
      throw ReplayMismatch("replay of run '" + request_.run_name + "': the search ended (" + end.reason + ") after " +
                           std::to_string(outcome_.replayed) + " of the " + std::to_string(run_.trial_count) +
                           " stored trials; this build does not reproduce the run");
    }
    if (stop_requested()) return interrupted();
    if (race_) {
      try {
        final_race();
      } catch (const RaceStopped&) {
        return interrupted();
      }
      if (stop_requested()) return interrupted();
    }
    outcome_.stop_reason = stop_reason_.empty() ? end.reason : stop_reason_;
    fill_outcome();
    progress_.finish();
    if (!validate_at_end() || stop_requested()) return interrupted();
    return finished();
  } catch (const execution::Aborted&) {
    return aborted();
  } catch (const std::exception& e) {
    mark_failed(e);
    throw;
  }
}

}  // namespace

TuneOutcome tune(const TuneRequest& request, execution::MatchExecutor& executor, process::Progress& progress, const process::StopRequests* stops) {
  return TuneSession(request, executor, progress, stops).run();
}

}  // namespace teamtune::tuner
