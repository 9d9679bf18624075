// teamtune bench: whole-match and physics-only speed, medians of several runs.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/command.h"
#include "app/options.h"
#include "measure/speed.h"

namespace teamtune::app {
namespace {

struct BenchOptions {
  int runs = 5;
  MatchConfigOptions config;
  bool json = false;
};

int run_bench(const BenchOptions& options) {
  const simcore::MatchConfig config = options.config.load();
  const measure::SpeedReport report = measure::measure_speed(config, options.runs, [&options](int run) {
    if (!options.json) std::cerr << "bench: run " << run << "/" << options.runs << " done\n";
  });
  const double simulated = report.simulated_seconds;
  const double chaser = report.figures[0].median_wall();
  const double learned_ratio = report.learned_kick_cost;
  if (options.json) {
    nlohmann::json out{{"runs", options.runs}, {"simulated_seconds", simulated}, {"learned_kick_cost", learned_ratio}};
    for (const measure::SpeedFigure& f : report.figures) {
      out["figures"].push_back({{"name", f.name},
                                {"wall_median", f.median_wall()},
                                {"realtime_factor", simulated / f.median_wall()},
                                {"relative_to_chaser", f.median_wall() / chaser}});
    }
    std::cout << out.dump(2) << '\n';
    return kExitOk;
  }
  std::cout << "median of " << options.runs << " runs, " << std::fixed << std::setprecision(1) << simulated
            << " simulated seconds each, one core\n";
  for (const measure::SpeedFigure& f : report.figures) {
    std::cout << "  " << std::left << std::setw(34) << f.name << std::right << std::setprecision(3) << std::setw(8)
              << f.median_wall() << " s wall " << std::setprecision(0) << std::setw(6) << simulated / f.median_wall()
              << "x real time " << std::setprecision(2) << std::setw(6) << f.median_wall() / chaser << "x chaser\n";
  }
  std::cout << "  the learned kick's cost: mrb-learned / mrb match " << std::setprecision(3) << learned_ratio
            << "x (median of the runs' ratios)\n";
  return kExitOk;
}

}  // namespace

Command bench_command() {
  return {"bench", "Measure simulation speed: full matches and the physics alone",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<BenchOptions>();
            sub.add_option("--runs", options->runs, "Runs per figure; the median is reported")
                ->capture_default_str()
                ->check(CLI::Range(1, 1000));
            options->config.add_to(sub);
            sub.add_flag("--json", options->json, "Print the figures as JSON");
            return [options] { return run_bench(*options); };
          }};
}

}  // namespace teamtune::app
