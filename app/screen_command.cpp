// teamtune screen: Morris' elementary effects of every tuned weight at once — a design of
// trajectories through the parameter space, every point a trial of the same matches,
// stored as a run of kind SCREEN and resumed like a tune — and the weights ranked by mu*.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/options.h"
#include "app/tabular.h"
#include "app/tuner_support.h"
#include "db/reader.h"
#include "tuner/run_config.h"
#include "tuner/run_flags.h"
#include "analysis/screen.h"

namespace teamtune::app {
namespace {

struct ScreenOptions {
  std::string db_path = "teamtune.db";
  std::string run;
  std::string weights_path;
  std::vector<std::string> situations;
  std::vector<std::string> goals;
  double lower = tuner::RunConfig{}.lower;
  double upper = tuner::RunConfig{}.upper;
  int trajectories = tuner::ScreenSpec{}.trajectories;
  int levels = tuner::ScreenSpec{}.levels;
  std::uint64_t seed = tuner::RunConfig{}.seed;
  std::optional<std::int64_t> max_matches;
  TrialMatchOptions trial;
  ExecutorOptions executor;
  bool quiet = false;
  bool results = false;
  std::optional<int> top;
  std::string format = "table";
};

tuner::RunConfig screen_config(const ScreenOptions& options) {
  tuner::RunConfig config;
  config.algorithm = tuner::kScreenAlgorithm;
  config.seed = options.seed;
  if (!options.weights_path.empty()) config.start = evaluator::Weights::from_file(options.weights_path);
  config.situations = tuner::parse_situations(options.situations, tuner::kSituationsFlag);
  config.goals = tuner::parse_goals(options.goals, tuner::kGoalsFlag);
  config.lower = options.lower;
  config.upper = options.upper;
  config.screen = tuner::ScreenSpec{options.trajectories, options.levels};
  options.trial.apply(config);
  config.validation_matches = 0;
  // the design's size, which check_screen also requires
  const int dimension = config.space().dimension();
  config.stopping.max_evals = options.trajectories * (dimension + 1);
  config.stopping.max_matches = options.max_matches;
  config.check();
  return config;
}

Tabular effects_table(const std::vector<analysis::ScreenRow>& rows, std::optional<int> top) {
  Tabular table;
  table.columns = {{"rank"}, {"situation"}, {"goal"}, {"mu_star", 4}, {"mu_star_se", 4}, {"mu", 4}, {"sigma", 4}, {"effects"}};
  for (const analysis::ScreenRow& row : rows) {
    if (top && row.rank > *top) break;
    table.rows.push_back({row.rank, row.situation, row.goal, row.effects.mu_star, row.effects.mu_star_se, row.effects.mu,
                          row.effects.sigma, row.effects.effects});
  }
  return table;
}

// The stored screen's table, whatever its state (a screen still running has fewer effects).
int print_results(const ScreenOptions& options, std::optional<int> top) {
  const db::Reader reader(options.db_path);
  const StoredRun run = stored_run_of_kind(reader, options.run, tuner::kScreenAlgorithm, "a screen");
  print_tabular(std::cout, effects_table(analysis::stored_screen(reader, run.id, run.config), top), parse_format(options.format));
  return kExitOk;
}

}  // namespace

Command screen_command() {
  return {"screen",
          "Screen every tuned weight by Morris' elementary effects: trajectories through the weights, every point a "
          "trial of the same matches, stored as a run of kind SCREEN (resumable like tune); weights ranked by mu*",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<ScreenOptions>();
            sub.add_option("--db", options->db_path, "The trial database (created if missing)")->capture_default_str();
            sub.add_option(tuner::kRunFlag, options->run, "The screen's name; the same command with the same settings resumes it")
                ->required();
            bounded(sub.add_option(tuner::kTrajectoriesFlag, options->trajectories,
                                   "r: Morris trajectories, each k + 1 points for k weights"),
                    kTrajectoryCount)
                ->capture_default_str();
            bounded(sub.add_option(tuner::kLevelsFlag, options->levels, "p: grid levels per weight (even)"),
                    kLevelCount)
                ->capture_default_str();
            sub.add_option(tuner::kSeedFlag, options->seed, "The design's seed")->check(kSeed)->capture_default_str();
            sub.add_option("--weights", options->weights_path,
                           "Weights file whose fixed weights and row scales the screen keeps (default: the default weights)");
            sub.add_option(tuner::kSituationsFlag, options->situations, "Situations to screen, comma-separated (default: all)")
                ->delimiter(',');
            sub.add_option(tuner::kGoalsFlag, options->goals, "Goal functions to screen, comma-separated (default: all)")
                ->delimiter(',');
            sub.add_option(tuner::kLowerFlag, options->lower, "Lower end of every weight's range (row-scaled units, as tune)")
                ->capture_default_str();
            sub.add_option(tuner::kUpperFlag, options->upper, "Upper end of every weight's range (row-scaled units, as tune)")
                ->capture_default_str();
            options->trial.add_to(sub, "point");
            sub.add_option(tuner::kMaxMatchesFlag, options->max_matches,
                           "The budget: refuses a design whose points x matches would exceed it");
            options->executor.add_to(sub);
            sub.add_flag("--quiet", options->quiet, "Print nothing but errors");
            sub.add_flag("--results", options->results,
                         "Only print the stored screen's weights ranked by mu* (a running screen: those so far)");
            sub.add_option("--top", options->top, "With --results, and after a screen: only the first K weights")
                ->check(CLI::Range(1, 1000));
            add_format_option(sub, options->format);
            return [options] {
              if (options->results) return print_results(*options, options->top);
              return play_tuning_run(
                  options->executor, options->quiet,
                  [&options] {
                    tuner::TuneRequest request;
                    request.database = options->db_path;
                    request.run_name = options->run;
                    request.config = screen_config(*options);
                    return request;
                  },
                  [&options] {
                    std::cout << "\n";
                    print_results(*options, options->top.value_or(20));
                  });
            };
          }};
}

}  // namespace teamtune::app
