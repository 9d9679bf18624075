// teamtune sweep: one weight over a range, or two on a grid, around a weights file; every
// point a trial of the same matches, stored as a run of kind SWEEP and resumed like a tune.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/options.h"
#include "app/tabular.h"
#include "app/tuner_support.h"
#include "base/statistics.h"
#include "db/reader.h"
#include "tuner/run_config.h"
#include "tuner/run_flags.h"
#include "analysis/sweep.h"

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
  bool results = false;
  std::string format = "table";
};

tuner::RunConfig sweep_config(const SweepOptions& options) {
  tuner::RunConfig config;
  config.algorithm = tuner::kSweepAlgorithm;
  if (!options.weights_path.empty()) config.start = evaluator::Weights::from_file(options.weights_path);
  if (options.axes.empty() || options.axes.size() > static_cast<std::size_t>(tuner::kMaxSweepAxes)) {
    throw std::invalid_argument(std::string(tuner::kWeightFlag) + ": give one weight (a curve) or two (a grid), not " +
                                std::to_string(options.axes.size()));
  }
  for (const std::string& axis : options.axes) config.sweep.push_back(tuner::parse_sweep_axis(axis, tuner::kWeightFlag));
  options.trial.apply(config);
  config.validation_matches = 0;
  config.stopping.max_evals = static_cast<int>(config.sweep_points().size());
  config.stopping.max_matches = options.max_matches;
  config.check();
  return config;
}

// Per point its weights and, per measure, the mean with its 95 % interval and the paired
// difference to the reference point with its interval; a table shows the objective's and
// the goal difference's, CSV and JSON every measure's.
Tabular response_table(const tuner::RunConfig& config, const analysis::SweepResponse& response) {
  Tabular table;
  table.columns.push_back({"trial"});
  for (const tuner::SweepAxis& axis : config.sweep) table.columns.push_back({tuner::weight_name(axis.situation, axis.goal), 4});
  for (const std::string& m : response.measures) {
    const bool shown = m == "objective" || m == "goals";
    for (const std::string suffix : {"", "_low", "_high", "_difference", "_difference_low", "_difference_high"}) {
      const bool in_table = shown && (suffix.empty() || suffix.rfind("_difference", 0) == 0);
      table.columns.push_back({m + suffix, 4, 0, in_table});
    }
  }
  for (const analysis::SweepPoint& p : response.points) {
    std::vector<nlohmann::ordered_json> row{p.number};
    for (const double x : p.x) row.emplace_back(x);
    for (std::size_t m = 0; m < response.measures.size(); ++m) {
      if (p.measures.empty()) {
        row.insert(row.end(), 6, nullptr);
        continue;
      }
      const base::Band& band = p.measures[m];
      const std::optional<base::Band>& d = p.differences[m];
      row.insert(row.end(), {band.mean, cell(band.low), cell(band.high), d ? nlohmann::ordered_json(d->mean) : nullptr,
                             d ? cell(d->low) : nullptr, d ? cell(d->high) : nullptr});
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

int print_results(const SweepOptions& options) {
  const db::Reader reader(options.db_path);
  const StoredRun run = stored_run_of_kind(reader, options.run, tuner::kSweepAlgorithm, "a sweep");
  const tuner::RunConfig& config = run.config;
  const analysis::SweepResponse response = analysis::stored_sweep(reader, run.id, config);
  const OutputFormat format = parse_format(options.format);
  if (format == OutputFormat::kTable && response.reference) {
    std::cout << "differences to trial " << *response.reference
              << " (the point nearest the start weights), paired by match, with 95 % intervals:\n";
  }
  print_tabular(std::cout, response_table(config, response), format);
  return kExitOk;
}

}  // namespace

Command sweep_command() {
  return {"sweep",
          "Vary one weight over a range (or two on a grid) around a weights file: every point a trial of the same "
          "matches, stored as a run of kind SWEEP (resumable like tune)",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<SweepOptions>();
            sub.add_option("--db", options->db_path, "The trial database (created if missing)")->capture_default_str();
            sub.add_option(tuner::kRunFlag, options->run, "The sweep's name; the same command with the same settings resumes it")
                ->required();
            sub.add_option(tuner::kWeightFlag, options->axes,
                           "SITUATION.GOAL=FROM:TO:N, N values from FROM to TO; twice for a grid (the second weight "
                           "varies fastest), e.g. ours_attack.shot_chance=0:2:9");
            sub.add_option("--weights", options->weights_path,
                           "Weights file the sweep varies around (default: the default weights)");
            options->trial.add_to(sub, "point");
            sub.add_option(tuner::kMaxMatchesFlag, options->max_matches,
                           "The budget: refuses a grid whose points x matches would exceed it");
            options->executor.add_to(sub);
            sub.add_flag("--quiet", options->quiet, "Print nothing but errors");
            sub.add_flag("--results", options->results,
                         "Only print the stored sweep's response: per point the means and the paired differences "
                         "to the point nearest the start, with 95 % intervals (--weight not needed)");
            add_format_option(sub, options->format);
            return [options] {
              if (options->results) return print_results(*options);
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
