// teamtune serve: the live dashboard of a trial database, read-only (docs/SERVE.md).
#include "app/command.h"
#include "reports/support.h"

#if TEAMTUNE_REPORTS
#include <iostream>
#include <limits>

#include "app/report_settings.h"
#include "serve/server.h"
#endif

namespace teamtune::app {
namespace {

constexpr const char* kSummary =
    "Serve a live dashboard of a trial database over HTTP (read-only; the runs, each run's report, its trials, any "
    "stored match played again in the replay viewer)";

}  // namespace

#if TEAMTUNE_REPORTS

namespace {

int run_serve(serve::ServeOptions options) {
  options.report = catalogue_report_options();
  serve::Server server(options);
  const int port = server.bind();
  if (!serve::is_loopback(options.host)) {
    std::cerr << "teamtune serve: warning: listening on " << options.host
              << ", not loopback: whoever reaches this address can read the whole database\n";
  }
  const std::string host = options.host.find(':') == std::string::npos ? options.host : "[" + options.host + "]";
  std::cout << "serving " << options.db.string() << " read-only on http://" << host << ":" << port
            << "/ (Ctrl-C stops)" << std::endl;
  server.run();
  return kExitOk;
}

}  // namespace

Command serve_command() {
  return {"serve", kSummary,
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<serve::ServeOptions>();
            sub.add_option("--db", options->db, "The trial database (opened read-only for every request, never written)")
                ->required();
            sub.add_option("--host", options->host,
                           "The address to listen on; another than loopback (127.0.0.1, ::1) only when asked, with a "
                           "warning")
                ->capture_default_str();
            sub.add_option("--port", options->port, "The port (0: any free port, printed)")
                ->check(CLI::Range(0, 65535))
                ->capture_default_str();
            sub.add_option("--threads", options->threads, "Requests answered at once (more wait their turn)")
                ->check(CLI::Range(1, serve::kMaxThreads))
                ->capture_default_str();
            sub.add_option("--replays", options->replays.at_once,
                           "Stored matches played again at the same time for the replay viewer, each in its own "
                           "worker process (" + std::to_string(options->replays.waiting) + " more wait their turn)")
                ->check(CLI::Range(1, 64))
                ->capture_default_str();
            return [options] { return run_serve(*options); };
          }};
}

#else

// a build without reports/: whatever the command line, the one line that says so (exit 2)
Command serve_command() {
  return {"serve", std::string(kSummary) + " [not in this build: TEAMTUNE_REPORTS=OFF]",
          [](CLI::App& sub) -> std::function<int()> {
            sub.allow_extras();
            return []() -> int { throw reports::no_report_support("serve"); };
          }};
}

#endif  // TEAMTUNE_REPORTS

}  // namespace teamtune::app
