// teamtune tune: a tuning run (or its resumption) — NLopt or CMA-ES over the
// goal-function weights, each trial K matches on worker processes, everything into the
// trial database.
#include <signal.h>
#include <unistd.h>

#include <iostream>
#include <optional>

#include "app/command.h"
#include "app/options.h"
#include "app/tuner_support.h"
#include "process/duration.h"
#include "tuner/run_flags.h"
#include "tuner/search.h"
#include "tuner/tuner.h"
#include "tuner/validation.h"

namespace teamtune::app {
namespace {

struct TuneOptions {
  std::string db_path = "teamtune.db";
  std::string run;
  std::string algorithm = tuner::RunConfig{}.algorithm;
  // MLSL and AUGLAG run the default algorithm inside unless told otherwise
  std::string local_algorithm = tuner::RunConfig{}.algorithm;
  std::uint64_t seed = tuner::RunConfig{}.seed;
  std::string start_path;
  std::vector<std::string> situations;
  std::vector<std::string> goals;
  double lower = tuner::RunConfig{}.lower;
  double upper = tuner::RunConfig{}.upper;
  double initial_step = tuner::RunConfig{}.initial_step;
  std::optional<int> population;
  std::uint64_t validation_first_seed = tuner::RunConfig{}.validation_first_seed;
  int validation_matches = tuner::RunConfig{}.validation_matches;
  std::optional<double> race;
  tuner::RaceRules race_rules;
  std::optional<int> max_evals;
  std::optional<std::int64_t> max_matches;
  std::string max_time;
  std::optional<double> stopval;
  std::optional<double> ftol_rel;
  std::optional<double> ftol_abs;
  std::optional<double> xtol_rel;
  std::optional<double> xtol_abs;
  TrialMatchOptions trial;
  ExecutorOptions executor;
  bool quiet = false;
  bool extend = false;
};

// the trials of a run that no stopping rule bounds
constexpr int kDefaultMaxEvals = 100;

// The run's config, checked (RunConfig::check: the algorithm too).
tuner::RunConfig run_config(const TuneOptions& options) {
  tuner::RunConfig config;
  config.algorithm = options.algorithm;
  if (tuner::needs_local_algorithm(options.algorithm)) config.local_algorithm = options.local_algorithm;
  config.seed = options.seed;
  if (!options.start_path.empty()) {
    config.start = evaluator::Weights::from_file(options.start_path);
  }
  config.situations = tuner::parse_situations(options.situations, tuner::kSituationsFlag);
  config.goals = tuner::parse_goals(options.goals, tuner::kGoalsFlag);
  config.lower = options.lower;
  config.upper = options.upper;
  config.initial_step = options.initial_step;
  config.population = options.population;
  options.trial.apply(config);
  config.validation_first_seed = options.validation_first_seed;
  config.validation_matches = options.validation_matches;
  if (options.race) {
    config.race = options.race_rules;
    config.race->level = *options.race;
  }
  config.stopping.max_evals = options.max_evals;
  config.stopping.max_matches = options.max_matches;
  if (!options.max_time.empty()) {
    config.stopping.max_time_seconds = process::parse_duration(options.max_time, tuner::kMaxTimeFlag);
  }
  if (!config.stopping.max_evals && !config.stopping.max_time_seconds && !config.stopping.max_matches) {
    config.stopping.max_evals = kDefaultMaxEvals;
  }
  config.stopping.stopval = options.stopval;
  config.stopping.ftol_rel = options.ftol_rel;
  config.stopping.ftol_abs = options.ftol_abs;
  config.stopping.xtol_rel = options.xtol_rel;
  config.stopping.xtol_abs = options.xtol_abs;
  config.check();
  return config;
}

// The run's held-out validations as stored (this session's and earlier ones): each one's
// mean goal difference in all and per opponent, then best against default, paired by
// match — the line a user reads first in the morning.
void print_held_out(const tuner::TuneRequest& request, std::int64_t run_id) {
  const db::Reader reader(request.database);
  const std::vector<db::StoredValidation> validations = reader.validations(run_id);
  const auto find = [&](const std::string& label) -> const db::StoredValidation* {
    for (auto it = validations.rbegin(); it != validations.rend(); ++it) {
      if (it->label == label) return &*it;
    }
    return nullptr;
  };
  for (const std::string label : {"best", "default", "start"}) {
    const db::StoredValidation* validation = find(label);
    if (validation == nullptr) continue;
    std::cout << "held-out '" << label << "' (" << validation->matches.size() << " matches): mean goal difference "
              << process::objective_text(validation->objective, validation->standard_error);
    if (request.config.opponents.size() > 1) {
      std::string list;
      for (const std::string& part : tuner::per_opponent_text(*validation, request.config)) {
        list += (list.empty() ? "" : ", ") + part;
      }
      std::cout << "; " << list;
    }
    std::cout << '\n';
  }
  const db::StoredValidation* best = find("best");
  const db::StoredValidation* defaults = find("default");
  if (best == nullptr || defaults == nullptr) return;
  if (const auto difference = tuner::compare_validations(*best, *defaults)) {
    std::cout << tuner::comparison_text("best", "default", *difference) << '\n';
  }
}

void print_summary(const tuner::TuneRequest& request, const tuner::TuneOutcome& outcome) {
  const std::string run = "run '" + request.run_name + "'";
  std::string state;
  switch (outcome.end) {
    case tuner::TuneEnd::kFinished: state = "finished (" + outcome.stop_reason + ")"; break;
    case tuner::TuneEnd::kAlreadyFinished: state = "was already finished; nothing to do"; break;
    case tuner::TuneEnd::kInterrupted:
      state = std::string("interrupted by ") + process::signal_name(outcome.signal) +
              " after the trial in flight; the same command resumes it";
      break;
    case tuner::TuneEnd::kAborted:
      state = std::string("stopped at once by a second ") + process::signal_name(outcome.signal) +
              " (the trial in flight was not stored); the same command resumes it";
      break;
  }
  std::cout << run << " " << state << ": " << outcome.trials << " trials (" << outcome.failed << " failed)";
  if (outcome.best_trial_id) {
    std::cout << "; best trial " << *outcome.best_number << " (id " << *outcome.best_trial_id
              << "): objective " << process::objective_text(outcome.best_objective, outcome.best_standard_error);
  }
  std::cout << '\n';
  if (!outcome.validations.empty()) print_held_out(request, outcome.run_id);
  if (request.config.is_screen() && outcome.end != tuner::TuneEnd::kAborted) {
    std::cout << "effects: teamtune screen --db " << request.database.string() << " --run " << request.run_name
              << " --results (or teamtune report)\n";
  } else if (request.config.is_sweep() && outcome.end != tuner::TuneEnd::kAborted) {
    std::cout << "response curves: teamtune report --db " << request.database.string() << " --run " << request.run_name
              << " -o sweep.html\n";
  } else if (outcome.best_trial_id && outcome.end != tuner::TuneEnd::kAborted) {
    std::cout << "best weights: teamtune best --db " << request.database.string() << " --run " << request.run_name
              << " -o best.json\n";
  }
}

int run_tune(const TuneOptions& options) {
  return play_tuning_run(options.executor, options.quiet, [&options] {
    tuner::TuneRequest request;
    request.database = options.db_path;
    request.run_name = options.run;
    request.config = run_config(options);
    request.extend = options.extend;
    return request;
  });
}

}  // namespace

int play_tuning_run(const ExecutorOptions& executor, bool quiet, const std::function<tuner::TuneRequest()>& request_of,
                    const std::function<void()>& after_summary) {
  const std::unique_ptr<execution::MpiWorld> cluster = executor.join_cluster();
  if (cluster && !cluster->coordinator()) return cluster->serve();
  const tuner::TuneRequest request = request_of();

  process::SignalWatch signals;
  // A second signal stops at once. Under MPI so does SIGTERM: that is what mpirun sends
  // every rank when it is interrupted, and it kills them a second later
  // (docs/CLUSTER.md, "Stopping").
  auto pool = executor.make_executor(request.config.match_config, cluster.get(), signals.fd(),
                                             [&signals, mpi = cluster != nullptr] {
                                               return signals.count() >= 2 || (mpi && signals.signal() == SIGTERM);
                                             });
  // under mpirun stdout looks like a terminal, but mpirun passes it on line by line
  const process::ProgressMode mode = quiet                                        ? process::ProgressMode::kQuiet
                                   : !cluster && ::isatty(STDOUT_FILENO) != 0 ? process::ProgressMode::kTerminal
                                                                                : process::ProgressMode::kLines;
  process::Progress progress(mode, std::cout);
  if (cluster) {
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    progress.message("MPI job of " + std::to_string(cluster->size()) + " ranks: rank 0 (pid " +
                     std::to_string(::getpid()) + " on " + host + ") coordinates, " +
                     std::to_string(cluster->size() - 1) + " play; kill -INT " + std::to_string(::getpid()) +
                     " there stops the run after the trial in flight");
  }
  // the stored trials are not this build's, or the first trials all failed
  const auto failed = [&](const std::exception& e) {
    progress.finish();
    std::cerr << "teamtune: " << e.what() << '\n';
    if (cluster) cluster->finish(kExitCheckFailed);
    return kExitCheckFailed;
  };
  tuner::TuneOutcome outcome;
  try {
    outcome = tuner::tune(request, *pool, progress, &signals);
  } catch (const tuner::ReplayMismatch& e) {
    return failed(e);
  } catch (const tuner::EveryTrialFailed& e) {
    return failed(e);
  }
  progress.finish();
  if (!quiet) {
    print_summary(request, outcome);
    if (after_summary && outcome.end != tuner::TuneEnd::kAborted) after_summary();
  }
  if (outcome.end == tuner::TuneEnd::kInterrupted || outcome.end == tuner::TuneEnd::kAborted) {
    const int code = 128 + (outcome.signal > 0 ? outcome.signal : SIGINT);
    if (cluster) cluster->finish(code);
    return code;
  }
  return kExitOk;
}

// --race and the race's rules (docs/TUNING.md, "Racing")
void add_race_options(CLI::App& sub, TuneOptions& options) {
  CLI::Option* race = sub.add_option(tuner::kRaceFlag, options.race,
                                     "Race at this one-sided level (e.g. 0.05): challengers meet the incumbent on "
                                     "common seed blocks, a final race on fresh seeds chooses the best (docs/TUNING.md, "
                                     "\"Racing\")");
  bounded(sub.add_option(tuner::kRaceMaxBlocksFlag, options.race_rules.max_blocks,
                         "With --race: training blocks an incumbent plays at most"),
          kBlockCount)
      ->needs(race)
      ->capture_default_str();
  bounded(sub.add_option(tuner::kFinalCandidatesFlag, options.race_rules.final_candidates,
                         "With --race: candidates of the final race (the incumbent and the best trials)"),
          kBlockCount)
      ->needs(race)
      ->capture_default_str();
  bounded(sub.add_option(tuner::kFinalBlocksFlag, options.race_rules.final_blocks,
                         "With --race: fresh blocks the final race plays at most"),
          kBlockCount)
      ->needs(race)
      ->capture_default_str();
  sub.add_option(tuner::kFinalFirstSeedFlag, options.race_rules.first_seed,
                 "With --race: first seed of the final race's blocks")
      ->check(kSeed)
      ->needs(race)
      ->capture_default_str();
}

// when the run stops: trials, matches, time, an objective reached, NLopt's tolerances
void add_stopping_options(CLI::App& sub, TuneOptions& options) {
  bounded(sub.add_option(tuner::kMaxEvalsFlag, options.max_evals,
                         "Stop after this many trials in all (default " + std::to_string(kDefaultMaxEvals) +
                             " when neither --max-time nor --max-matches is given)"),
          kTrialCount);
  sub.add_option(tuner::kMaxMatchesFlag, options.max_matches,
                 "Stop before trials and races would play more matches than this in all (with --race, the "
                 "final race's matches are kept aside from it)");
  sub.add_option(tuner::kMaxTimeFlag, options.max_time, "Stop after this much trial time in all, e.g. 90s, 30m, 8h");
  sub.add_option(tuner::kStopvalFlag, options.stopval, "Stop once a trial's objective reaches this");
  sub.add_option(tuner::kFtolRelFlag, options.ftol_rel, "NLopt relative tolerance on the objective");
  sub.add_option(tuner::kFtolAbsFlag, options.ftol_abs, "NLopt absolute tolerance on the objective");
  sub.add_option(tuner::kXtolRelFlag, options.xtol_rel, "NLopt relative tolerance on the weights");
  sub.add_option(tuner::kXtolAbsFlag, options.xtol_abs, "NLopt absolute tolerance on the weights");
}

Command tune_command() {
  return {"tune", "Tune the goal-function weights with NLopt or CMA-ES (or resume a run): trials of matches on worker processes",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<TuneOptions>();
            sub.add_option("--db", options->db_path, "The trial database (created if missing)")->capture_default_str();
            sub.add_option(tuner::kRunFlag, options->run, "The run's name; the same command with the same settings resumes it")
                ->required();
            sub.add_option(tuner::kAlgorithmFlag, options->algorithm,
                           "CMAES (pagmo's CMA-ES) or an NLopt algorithm, e.g. LN_COBYLA, LN_SBPLX, LN_BOBYQA, GN_ISRES "
                           "(docs/TUNING.md compares them)")
                ->capture_default_str();
            bounded(sub.add_option(tuner::kPopulationFlag, options->population,
                                   "CMAES: points per generation, played as one batch (default 4 + floor(3 ln n), at "
                                   "least 5)"),
                    kPopulationCount);
            sub.add_option(tuner::kLocalAlgorithmFlag, options->local_algorithm,
                           "The local algorithm inside MLSL and AUGLAG")
                ->capture_default_str();
            sub.add_option(tuner::kSeedFlag, options->seed, "Run seed: the search's (nlopt_srand, CMA-ES)")
                ->check(kSeed)
                ->capture_default_str();
            sub.add_option("--start", options->start_path, "Weights file to start from (default: the default weights)");
            sub.add_option(tuner::kSituationsFlag, options->situations, "Situations to tune, comma-separated (default: all)")
                ->delimiter(',');
            sub.add_option(tuner::kGoalsFlag, options->goals, "Goal functions to tune, comma-separated (default: all)")
                ->delimiter(',');
            sub.add_option(tuner::kLowerFlag, options->lower, "Lower bound of every tuned weight (in its row's power-of-two scaled units)")->capture_default_str();
            sub.add_option(tuner::kUpperFlag, options->upper, "Upper bound of every tuned weight (in its row's power-of-two scaled units)")->capture_default_str();
            sub.add_option(tuner::kInitialStepFlag, options->initial_step, "Initial step of every weight (CMAES: its sigma)")
                ->capture_default_str();
            options->trial.add_to(sub, "trial");
            sub.add_option(tuner::kValidationFirstSeedFlag, options->validation_first_seed,
                           "First held-out match seed (must not meet the training seeds)")
                ->check(kSeed)
                ->capture_default_str();
            bounded(sub.add_option(tuner::kValidationMatchesFlag, options->validation_matches,
                                   "Held-out matches for best and default weights at the end (0: none)"),
                    kValidationMatchCount)
                ->capture_default_str();
            add_race_options(sub, *options);
            add_stopping_options(sub, *options);
            sub.add_flag(tuner::kExtendFlag, options->extend,
                         "Give the stored run (finished or not) this command's --max-evals, --max-matches and "
                         "--max-time, every other setting as stored: it replays its trials and goes on (not with "
                         "--race; docs/TUNING.md, \"Extending a run\")");
            options->executor.add_to(sub);
            sub.add_flag("--quiet", options->quiet, "Print nothing but errors");
            return [options] { return run_tune(*options); };
          }};
}

}  // namespace teamtune::app
