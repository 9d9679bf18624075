// teamtune bench: whole-match and physics-only speed, medians of several runs.
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "agent/team.h"
#include "app/command.h"
#include "app/options.h"
#include "simcore/match.h"
#include "simcore/physics.h"
#include "simcore/random.h"

namespace teamtune::app {
namespace {

struct BenchOptions {
  int runs = 5;
  MatchConfigOptions config;
  bool json = false;
};

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The same bodies and static geometry as a match, every player driven by a random
// force each step, no agents, referee or vision: the physics floor of a match.
double physics_only(const simcore::MatchConfig& config, double seconds, std::uint64_t seed) {
  simcore::Random random(seed);
  const simcore::Field field = simcore::Field::draw(config, random);
  simcore::Physics physics(config, field, seed);
  const int players = 2 * config.player.per_team;
  for (int i = 0; i < players; ++i) {
    physics.set_position(simcore::player_body(i), {random.uniform(-1, 1) * field.half_length(),
                                                   random.uniform(-1, 1) * field.half_width(), config.player.radius});
  }
  const double max_force = config.drive.max_power * config.drive.force_factor;
  const auto steps = static_cast<long>(seconds / config.physics.step);
  const auto start = std::chrono::steady_clock::now();
  for (long s = 0; s < steps; ++s) {
    for (int i = 0; i < players; ++i) {
      physics.add_force(simcore::player_body(i),
                        {random.uniform(-1, 1) * max_force, random.uniform(-1, 1) * max_force, 0});
    }
    physics.step(config.physics.step);
  }
  return seconds_since(start);
}

int run_bench(const BenchOptions& options) {
  const simcore::MatchConfig config = options.config.load();
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  std::vector<double> match_wall;
  std::vector<double> physics_wall;
  double simulated = 0;
  for (int run = 0; run < options.runs; ++run) {
    simcore::Match match(config, static_cast<std::uint64_t>(run + 1), chaser, chaser);
    const simcore::MatchResult result = match.run();
    simulated = result.simulated_seconds;
    match_wall.push_back(result.wall_seconds);
    physics_wall.push_back(physics_only(config, simulated, static_cast<std::uint64_t>(run + 1)));
    if (!options.json) std::cerr << "bench: run " << run + 1 << "/" << options.runs << " done\n";
  }
  const double match_median = median(match_wall);
  const double physics_median = median(physics_wall);
  if (options.json) {
    std::cout << nlohmann::json{{"runs", options.runs},
                                {"simulated_seconds", simulated},
                                {"match_chaser_vs_chaser", {{"wall_median", match_median},
                                                            {"realtime_factor", simulated / match_median}}},
                                {"physics_only", {{"wall_median", physics_median},
                                                  {"realtime_factor", simulated / physics_median}}}}
                     .dump(2)
              << '\n';
    return kExitOk;
  }
  std::cout << std::fixed << std::setprecision(3);
  std::cout << "median of " << options.runs << " runs, " << simulated << " simulated seconds each, one core\n";
  std::cout << "  chaser vs chaser match  " << match_median << " s wall  " << std::setprecision(0)
            << simulated / match_median << "x real time\n"
            << std::setprecision(3);
  std::cout << "  physics only            " << physics_median << " s wall  " << std::setprecision(0)
            << simulated / physics_median << "x real time\n";
  return kExitOk;
}

}  // namespace

Command bench_command() {
  return {"bench", "Measure simulation speed (simulated seconds per wall second)",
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
