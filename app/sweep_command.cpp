// teamtune sweep: one weight over a range, or two on a grid, around a weights file; every
// point a trial of the same matches, stored as a run of kind SWEEP and resumed like a tune.
#include <memory>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/options.h"
#include "app/tuner_support.h"
#include "tuner/run_config.h"

namespace teamtune::app {
namespace {

struct SweepOptions {
  std::string db_path = "teamtune.db";
  std::string run;
  std::string weights_path;
  std::vector<std::string> axes;
  std::optional<std::int64_t> max_matches;
  TrialMatchOptions trial;
  ExecutorOptions executor;
  bool quiet = false;
};

tuner::RunConfig sweep_config(const SweepOptions& options) {
  tuner::RunConfig config;
  config.algorithm = tuner::kSweepAlgorithm;
  if (!options.weights_path.empty()) config.start = evaluator::Weights::from_file(options.weights_path);
  if (options.axes.empty() || options.axes.size() > static_cast<std::size_t>(tuner::kMaxSweepAxes)) {
    throw std::invalid_argument("--weight: give one weight (a curve) or two (a grid), not " +
                                std::to_string(options.axes.size()));
  }
  for (const std::string& axis : options.axes) config.sweep.push_back(tuner::parse_sweep_axis(axis, "--weight"));
  options.trial.apply(config);
  config.validation_matches = 0;
  config.stopping.max_evals = static_cast<int>(config.sweep_points().size());
  config.stopping.max_matches = options.max_matches;
  config.check();
  return config;
}

}  // namespace

Command sweep_command() {
  return {"sweep",
          "Vary one weight over a range (or two on a grid) around a weights file: every point a trial of the same "
          "matches, stored as a run of kind SWEEP (resumable like tune)",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<SweepOptions>();
            sub.add_option("--db", options->db_path, "The trial database (created if missing)")->capture_default_str();
            sub.add_option("--run", options->run, "The sweep's name; the same command with the same settings resumes it")
                ->required();
            sub.add_option("--weight", options->axes,
                           "SITUATION.GOAL=FROM:TO:N, N values from FROM to TO; twice for a grid (the second weight "
                           "varies fastest), e.g. ours_attack.shot_chance=0:2:9")
                ->required();
            sub.add_option("--weights", options->weights_path,
                           "Weights file the sweep varies around (default: the default weights)");
            options->trial.add_to(sub, "point");
            sub.add_option("--max-matches", options->max_matches,
                           "The budget: refuses a grid whose points x matches would exceed it");
            options->executor.add_to(sub);
            sub.add_flag("--quiet", options->quiet, "Print nothing but errors");
            return [options] {
              return play_tuning_run(options->executor, options->quiet, [&options] {
                tuner::TuneRequest request;
                request.database = options->db_path;
                request.run_name = options->run;
                request.config = sweep_config(*options);
                return request;
              });
            };
          }};
}

}  // namespace teamtune::app
