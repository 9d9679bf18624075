// teamtune validate: plays a trial's weights (or a weights file) on its run's held-out
// seeds and stores the validation (mean goal difference ± standard error).
#include <iostream>
#include <optional>

#include "app/command.h"
#include "app/tuner_support.h"
#include "base/field_error.h"
#include "db/reader.h"
#include "db/writer.h"
#include "process/database_lock.h"
#include "process/progress.h"
#include "tuner/run_flags.h"
#include "tuner/stored_run.h"
#include "tuner/validation.h"

namespace teamtune::app {
namespace {

struct ValidateOptions {
  std::string db_path;
  std::optional<std::int64_t> trial_id;
  std::string run;
  std::string weights;
  int matches = tuner::RunConfig{}.validation_matches;
  std::string label;
  ExecutorOptions executor;
};

int run_validate(const ValidateOptions& options) {
  const std::unique_ptr<execution::MpiWorld> cluster = options.executor.join_cluster();
  if (cluster && !cluster->coordinator()) return cluster->serve();
  if (options.trial_id.has_value() == !options.weights.empty()) {
    throw std::invalid_argument("validate: give either --trial ID, or --run R with --weights FILE");
  }
  if (options.matches < 1) throw base::field_error("", tuner::kMatchesFlag, std::to_string(options.matches), "must be >= 1");
  tuner::ValidationRequest request;
  request.matches = options.matches;
  std::int64_t run_id = 0;
  std::string run_name;
  tuner::RunConfig config;
  {
    const db::Reader reader(options.db_path);
    if (options.trial_id) {
      const auto trial = reader.trial(*options.trial_id);
      if (!trial) {
        throw std::invalid_argument(reader.file().string() + ": no trial with id " + std::to_string(*options.trial_id));
      }
      run_id = trial->summary.run_id;
      run_name = trial->run_name;
      config = tuner::stored_run_config(reader, run_id);
      request.weights = tuner::weights_of(trial->params, config, "trial " + std::to_string(trial->summary.id));
      request.trial_id = trial->summary.id;
      request.label = "trial " + std::to_string(trial->summary.number);
    } else {
      const db::RunSummary run = reader.existing_run(options.run);
      run_id = run.id;
      run_name = run.name;
      config = tuner::stored_run_config(reader, run_id);
      const agent::TeamSpec team = agent::parse_team_spec(options.weights);
      if (!team.decision_layer) {
        throw std::invalid_argument("--weights = '" + options.weights + "': not a weights file (or mrb, mrb-learned)");
      }
      request.weights = team.weights;
      request.kick_policy = team.kick_policy;
      request.label = options.weights;
    }
  }
  if (!options.label.empty()) request.label = options.label;
  base::check_plain_name(options.label.empty() ? "--weights" : "--label", request.label, "validation label");
  (void)config.validation_seeds(options.matches);

  // the lock is released last: closing its descriptor drops the writer's POSIX locks
  const process::DatabaseLock lock(options.db_path);
  db::Writer writer(options.db_path);
  auto pool = options.executor.make_executor(config.match_config, cluster.get());
  const tuner::ValidationResult result = tuner::validate(writer, run_id, config, request, *pool);
  const std::vector<std::uint64_t> seeds = config.validation_seeds(options.matches);
  std::cout << "validation " << result.validation_id << " '" << result.label << "' of run '" << run_name
            << "': mean goal difference " << process::objective_text(result.score.objective, result.score.standard_error)
            << " over " << result.matches << " held-out matches (seeds " << seeds.front() << ".." << seeds.back()
            << "), possession difference " << process::objective_text(result.score.mean_possession_difference, std::nullopt)
            << '\n';
  return kExitOk;
}

}  // namespace

Command validate_command() {
  return {"validate", "Play a trial's weights on its run's held-out seeds and store the validation",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<ValidateOptions>();
            sub.add_option("--db", options->db_path, "The trial database")->required();
            auto* trial = sub.add_option("--trial", options->trial_id, "The trial, by id (see teamtune trials)");
            auto* run = sub.add_option("--run", options->run, "With --weights: the run whose seeds and opponents to use")
                            ->excludes(trial);
            sub.add_option("--weights", options->weights, "With --run: a weights file (or mrb, the default weights; mrb-learned, them with the learned kick)")
                ->needs(run)
                ->excludes(trial);
            bounded(sub.add_option(tuner::kMatchesFlag, options->matches, "Held-out matches"), kMatchCount)
                ->capture_default_str();
            sub.add_option("--label", options->label, "The validation's label (default: 'trial N' or the file)");
            options->executor.add_to(sub);
            return [options] { return run_validate(*options); };
          }};
}

}  // namespace teamtune::app
