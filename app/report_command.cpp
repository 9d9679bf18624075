// teamtune report: one self-contained HTML report of a trial database (docs/REPORTS.md).
#include "app/command.h"
#include "app/options.h"
#include "base/files.h"
#include "reports/support.h"

#if TEAMTUNE_REPORTS
#include <ctime>
#include <iostream>
#include <limits>

#include "app/report_settings.h"
#include "db/reader.h"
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

int run_report(const ReportCommandOptions& options) {
  base::check_command_files({{options.output, "-o"}}, base::database_inputs(options.db_path, "--db"));
  const db::Reader reader(options.db_path);
  reports::ReportOptions report = catalogue_report_options();
  report.runs = options.runs;
  report.top_trials = options.top;
  report.generated_at = utc_now();
  const reports::WrittenReport written = reports::write_report(reader, report, options.output);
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
            bounded(sub.add_option("--top", options->top, "Rows of each run's top-trials table"), kRowCount)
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
