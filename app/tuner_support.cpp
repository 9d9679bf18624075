#include "app/tuner_support.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "tuner/duration.h"

namespace teamtune::app {

void ExecutorOptions::add_to(CLI::App& sub) {
  sub.add_option("--workers", workers, "Worker processes playing matches at once (default: one per CPU)")
      ->check(CLI::Range(1, 1024));
  sub.add_option("--match-timeout", match_timeout,
                 "A worker silent this long in one match is killed and the match retried, e.g. 90s, 5m "
                 "(default: 60 s + half the match's simulated seconds)");
}

std::unique_ptr<tuner::WorkerPool> ExecutorOptions::make_pool(const simcore::MatchConfig& config, int cancel_fd,
                                                              std::function<bool()> abort_now) const {
  tuner::WorkerPoolOptions options;
  options.command = {"/proc/self/exe", "worker"};
  options.workers = workers > 0 ? workers : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  if (match_timeout.empty()) {
    const double simulated = 2 * (config.referee.half_seconds + config.referee.wait_before_kick_off);
    options.match_timeout_seconds = 60 + simulated / 2;
  } else {
    options.match_timeout_seconds = tuner::parse_duration(match_timeout, "--match-timeout");
  }
  options.cancel_fd = cancel_fd;
  options.abort_now = std::move(abort_now);
  return std::make_unique<tuner::WorkerPool>(std::move(options));
}

tuner::RunConfig stored_run_config(const db::Reader& reader, std::int64_t run_id) {
  const auto detail = reader.run_detail(run_id);
  const std::string source = reader.file().string() + ": run " + std::to_string(run_id) + " config";
  if (!detail) throw std::invalid_argument(reader.file().string() + ": no run with id " + std::to_string(run_id));
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(detail->config_json);
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(source + ": not valid JSON");
  }
  return tuner::RunConfig::from_json(document, source);
}

}  // namespace teamtune::app
