// teamtune report: one self-contained HTML report of a trial database (docs/REPORTS.md).
#include "app/command.h"
#include "base/files.h"
#include "reports/support.h"

#if TEAMTUNE_REPORTS
#include <ctime>
#include <iostream>
#include <limits>

#include "db/reader.h"
#include "evaluator/goal_functions.h"
#include "evaluator/situation.h"
#include "evaluator/weights.h"
#include "reports/report.h"
#endif

namespace teamtune::app {
namespace {

constexpr const char* kSummary = "Write one self-contained HTML report of a trial database (opens offline)";

}  // namespace

#if TEAMTUNE_REPORTS

namespace {

struct ReportCommandOptions {
  std::string db_path;
  std::vector<std::string> runs;
  int top = 10;
  std::string output;
};

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

// the evaluator's catalogue order and default weights, which the report takes as options
reports::ReportOptions report_options(const ReportCommandOptions& options) {
  reports::ReportOptions report;
  report.runs = options.runs;
  report.top_trials = options.top;
  report.generated_at = utc_now();
  reports::ReferenceWeights defaults;
  defaults.source = "the built-in default weights (team mrb, evaluator/data/default_weights.json)";
  for (int s = 0; s < evaluator::kSituationCount; ++s) {
    const auto situation = static_cast<evaluator::TacticalSituation>(s);
    report.situation_order.emplace_back(evaluator::situation_name(situation));
    for (int g = 0; g < evaluator::kGoalCount; ++g) {
      const auto goal = static_cast<evaluator::GoalId>(g);
      if (s == 0) report.goal_order.emplace_back(evaluator::goal_name(goal));
      defaults.values.push_back(
          {evaluator::situation_name(situation), evaluator::goal_name(goal), evaluator::Weights::defaults().get(situation, goal)});
    }
  }
  report.default_weights = std::move(defaults);
  return report;
}

int run_report(const ReportCommandOptions& options) {
  base::check_output_is_not_input(options.output, "-o", base::database_inputs(options.db_path, "--db"));
  const db::Reader reader(options.db_path);
  const reports::WrittenReport written = reports::write_report(reader, report_options(options), options.output);
  std::cout << options.output << ": " << written.runs << (written.runs == 1 ? " run, " : " runs, ") << written.trials
            << (written.trials == 1 ? " trial, " : " trials, ") << (written.bytes + 512) / 1024 << " KiB\n";
  return kExitOk;
}

}  // namespace

Command report_command() {
  return {"report", kSummary,
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<ReportCommandOptions>();
            sub.add_option("--db", options->db_path, "The trial database (never created or changed by this command)")
                ->required();
            sub.add_option("--run", options->runs,
                           "A run by name or id; repeat for several runs side by side (default: every run)");
            sub.add_option("--top", options->top, "Rows of each run's top-trials table")
                ->check(CLI::Range(1, std::numeric_limits<int>::max()))
                ->capture_default_str();
            sub.add_option("-o,--output", options->output, "The HTML file to write (replaced atomically)")->required();
            return [options] { return run_report(*options); };
          }};
}

#else

// a build without reports/: whatever the command line, the one line that says so (exit 2)
Command report_command() {
  return {"report", std::string(kSummary) + " [not in this build: TEAMTUNE_REPORTS=OFF]",
          [](CLI::App& sub) -> std::function<int()> {
            sub.allow_extras();
            return []() -> int { throw reports::no_report_support("report"); };
          }};
}

#endif  // TEAMTUNE_REPORTS

}  // namespace teamtune::app
