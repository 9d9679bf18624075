// teamtune runs: the runs of a trial database, one line each.
#include <algorithm>
#include <iostream>
#include <vector>

#include "app/command.h"
#include "app/tabular.h"
#include "db/reader.h"

namespace teamtune::app {
namespace {

struct RunsOptions {
  std::string db_path;
  std::string format = "table";
};

// Whether the best trial was chosen by the final race rather than by the highest
// objective: true/false in CSV and JSON; in a table a mark, "race", on the runs it
// concerns, in a column shown only when some run raced (a file without races gets no
// column that is empty on every row).
nlohmann::ordered_json chosen_cell(const db::RunSummary& run, OutputFormat format) {
  if (format != OutputFormat::kTable) return run.chosen;
  return run.chosen ? nlohmann::ordered_json("race") : nlohmann::ordered_json(nullptr);
}

int run_runs(const RunsOptions& options) {
  const db::Reader reader(options.db_path);
  const OutputFormat format = parse_format(options.format);
  const std::vector<db::RunSummary> runs = reader.runs();
  const bool any_chosen = std::any_of(runs.begin(), runs.end(), [](const db::RunSummary& run) { return run.chosen; });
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
                   {"git_commit", -1, 0, false},
                   // last, so that CSV read by position keeps working
                   {"chosen", -1, 0, any_chosen}};
  for (const db::RunSummary& run : runs) {
    table.rows.push_back({run.id, run.name, run.algorithm, std::string(db::to_string(run.status)), run.trial_count,
                          run.failed_count, cell(run.best_objective), cell(run.best_standard_error),
                          cell(run.best_number), cell(run.best_trial_id), run.seed, run.started_at,
                          cell(run.last_trial_at), cell(run.ended_at), run.git_commit, chosen_cell(run, format)});
  }
  print_tabular(std::cout, table, format);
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
