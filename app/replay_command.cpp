// teamtune replay: the replay viewer (HTML, canvas) of a match record (docs/REPORTS.md).
#include "app/command.h"
#include "base/files.h"
#include "reports/support.h"

#if TEAMTUNE_REPORTS
#include <iostream>

#include "reports/replay.h"
#endif

namespace teamtune::app {
namespace {

constexpr const char* kSummary = "Write the replay viewer (self-contained HTML) of a match record";

}  // namespace

#if TEAMTUNE_REPORTS

namespace {

struct ReplayOptions {
  std::string record_path;
  std::string output;
};

int run_replay(const ReplayOptions& options) {
  base::check_command_files({{options.output, "-o"}}, {{options.record_path, "given as --record"}});
  const nlohmann::json record = reports::read_match_record(options.record_path);
  const std::filesystem::path record_path(options.record_path);
  reports::write_replay(record, record_path.filename().string(), options.output);
  const nlohmann::json& last = record["frames"].back();  // its score columns: the final score
  std::cout << options.output << ": " << record["teams"]["left"].get<std::string>() << " " << last[4] << " - " << last[5]
            << " " << record["teams"]["right"].get<std::string>() << ", " << record["frames"].size() << " frames\n";
  return kExitOk;
}

}  // namespace

Command replay_command() {
  return {"replay", kSummary,
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<ReplayOptions>();
            sub.add_option("--record", options->record_path, "A match record (teamtune match --record FILE)")->required();
            sub.add_option("-o,--output", options->output, "The HTML file to write (replaced atomically)")->required();
            return [options] { return run_replay(*options); };
          }};
}

#else

// a build without reports/: whatever the command line, the one line that says so (exit 2)
Command replay_command() {
  return {"replay", std::string(kSummary) + " [not in this build: TEAMTUNE_REPORTS=OFF]",
          [](CLI::App& sub) -> std::function<int()> {
            sub.allow_extras();
            return []() -> int { throw reports::no_report_support("replay"); };
          }};
}

#endif  // TEAMTUNE_REPORTS

}  // namespace teamtune::app
