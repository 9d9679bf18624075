// teamtune best: the best trial's weights of a run as a weights file (docs/FILE-FORMATS.md)
// that `teamtune match --left FILE` and `teamtune tune --start FILE` accept.
#include <iostream>

#include "app/command.h"
#include "base/files.h"
#include "db/reader.h"
#include "process/progress.h"
#include "tuner/run_config.h"
#include "tuner/stored_run.h"

namespace teamtune::app {
namespace {

struct BestOptions {
  std::string db_path;
  std::string run;
  std::string output;
};

int run_best(const BestOptions& options) {
  base::check_command_files({{options.output, "-o"}}, base::database_inputs(options.db_path, "--db"));
  const db::Reader reader(options.db_path);
  const db::RunSummary run = reader.existing_run(options.run);
  if (!run.best_trial_id) {
    throw std::invalid_argument(reader.file().string() + ": run '" + run.name + "' has no successful trial yet");
  }
  const tuner::RunConfig config = tuner::stored_run_config(reader, run.id);
  const auto trial = reader.trial(*run.best_trial_id);
  const evaluator::Weights weights =
      tuner::weights_of(trial->params, config, reader.file().string() + ": trial " + std::to_string(trial->summary.id));
  const std::string text = weights.to_json().dump(2) + "\n";
  if (options.output.empty()) {
    std::cout << text;
    return kExitOk;
  }
  base::write_file_atomically(options.output, text);
  std::cout << "wrote " << options.output << ": trial " << trial->summary.number << " (id " << trial->summary.id
            << ") of run '" << run.name << "', objective "
            << process::objective_text(trial->summary.objective, trial->summary.standard_error) << '\n';
  return kExitOk;
}

}  // namespace

Command best_command() {
  return {"best", "Write the best trial's weights of a run as a weights file",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<BestOptions>();
            sub.add_option("--db", options->db_path, "The trial database (never created by this command)")->required();
            sub.add_option("--run", options->run, "The run, by name or id")->required();
            sub.add_option("-o,--output", options->output, "The weights file to write (default: standard output)");
            return [options] { return run_best(*options); };
          }};
}

}  // namespace teamtune::app
