// teamtune reproduce: plays a stored trial's matches again and compares every match's
// score and state hash with the stored ones (exit 0 identical, 1 at the first difference).
#include <iostream>

#include "app/command.h"
#include "app/tuner_support.h"
#include "db/reader.h"
#include "tuner/stored_run.h"
#include "tuner/validation.h"

namespace teamtune::app {
namespace {

struct ReproduceOptions {
  std::string db_path;
  std::int64_t trial_id = 0;
  ExecutorOptions executor;
};

int run_reproduce(const ReproduceOptions& options) {
  const std::unique_ptr<execution::MpiWorld> cluster = options.executor.join_cluster();
  if (cluster && !cluster->coordinator()) return cluster->serve();
  const db::Reader reader(options.db_path);
  const auto trial = reader.trial(options.trial_id);
  if (!trial) {
    throw std::invalid_argument(reader.file().string() + ": no trial with id " + std::to_string(options.trial_id));
  }
  const tuner::RunConfig config = tuner::stored_run_config(reader, trial->summary.run_id);
  auto pool = options.executor.make_executor(config.match_config, cluster.get());
  const tuner::ReproduceReport report = tuner::reproduce(*trial, config, *pool);
  const std::string name = "trial " + std::to_string(trial->summary.id) + " (run '" + trial->run_name + "' number " +
                           std::to_string(trial->summary.number) + ")";
  if (report.difference) {
    std::cout << name << " differs: " << *report.difference << '\n';
    return kExitCheckFailed;
  }
  std::cout << name << ": " << report.matches << " matches reproduced identically (scores and state hashes)\n";
  return kExitOk;
}

}  // namespace

Command reproduce_command() {
  return {"reproduce", "Play a stored trial's matches again and compare scores and state hashes",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<ReproduceOptions>();
            sub.add_option("--db", options->db_path, "The trial database (never changed by this command)")->required();
            sub.add_option("--trial", options->trial_id, "The trial, by id (see teamtune trials)")->required();
            options->executor.add_to(sub);
            return [options] { return run_reproduce(*options); };
          }};
}

}  // namespace teamtune::app
