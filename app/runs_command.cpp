// teamtune runs: the runs of a trial database, one line each.
#include <iostream>

#include "app/command.h"
#include "app/tabular.h"
#include "db/reader.h"

namespace teamtune::app {
namespace {

struct RunsOptions {
  std::string db_path;
  std::string format = "table";
};

int run_runs(const RunsOptions& options) {
  const db::Reader reader(options.db_path);
  constexpr std::size_t kSeconds = 19;  // 2026-12-14T17:21:04 of the stored milliseconds
  Tabular table;
  table.columns = {{"id"},
                   {"name"},
                   {"algorithm"},
                   {"status"},
                   {"trials"},
                   {"failed"},
                   {"best_objective", 4},
                   {"best_se", 4},
                   {"best_trial"},
                   {"best_trial_id"},
                   {"seed", -1, 0, false},
                   {"started_at", -1, kSeconds, false},
                   {"last_trial_at", -1, kSeconds},
                   {"ended_at", -1, kSeconds, false},
                   {"git_commit", -1, 0, false}};
  for (const db::RunSummary& run : reader.runs()) {
    table.rows.push_back({run.id, run.name, run.algorithm, std::string(db::to_string(run.status)), run.trial_count,
                          run.failed_count, cell(run.best_objective), cell(run.best_standard_error),
                          cell(run.best_number), cell(run.best_trial_id), run.seed, run.started_at,
                          cell(run.last_trial_at), cell(run.ended_at), run.git_commit});
  }
  print_tabular(std::cout, table, parse_format(options.format));
  return kExitOk;
}

}  // namespace

Command runs_command() {
  return {"runs", "List the tuning runs of a trial database",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<RunsOptions>();
            sub.add_option("--db", options->db_path, "The trial database (never created by this command)")
                ->required();
            add_format_option(sub, options->format);
            return [options] { return run_runs(*options); };
          }};
}

}  // namespace teamtune::app
