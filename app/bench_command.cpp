// teamtune bench: whole-match and physics-only speed, medians of several runs.
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agent/team.h"
#include "app/command.h"
#include "app/options.h"
#include "base/statistics.h"
#include "measure/play_match.h"
#include "simcore/match.h"
#include "simcore/physics.h"
#include "simcore/streams.h"

namespace teamtune::app {
namespace {

struct BenchOptions {
  int runs = 5;
  MatchConfigOptions config;
  bool json = false;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The same bodies and static geometry as a match, every player driven by a random
// force each step, no agents, referee or vision: the physics floor of a match.
double physics_only(const simcore::MatchConfig& config, double seconds, std::uint64_t seed) {
  base::Random random(seed);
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

struct Figure {
  std::string name;
  std::vector<double> wall;
  double median_wall() const { return base::median(wall); }
};

int run_bench(const BenchOptions& options) {
  const simcore::MatchConfig config = options.config.load();
  // full matches of each reference team against itself, then the physics alone;
  // interleaved run by run so that a noisy neighbour affects every figure alike
  std::vector<std::string> teams{"chaser", "simple", "mrb", "mrb-learned"};
  std::vector<Figure> figures;
  for (const std::string& team : teams) figures.push_back({team + " vs " + team + " match", {}});
  figures.push_back({"physics only", {}});
  double simulated = 0;
  for (int run = 0; run < options.runs; ++run) {
    const auto seed = static_cast<std::uint64_t>(run + 1);
    for (std::size_t t = 0; t < teams.size(); ++t) {
      const agent::TeamSpec spec = agent::parse_team_spec(teams[t]);
      const simcore::MatchResult result = measure::play_match(config, seed, spec, spec).result;
      simulated = result.simulated_seconds;
      figures[t].wall.push_back(result.wall_seconds);
    }
    figures.back().wall.push_back(physics_only(config, simulated, seed));
    if (!options.json) std::cerr << "bench: run " << run + 1 << "/" << options.runs << " done\n";
  }
  const double chaser = figures[0].median_wall();
  // what the learned kick costs: the median of each run's ratio (the two matches of a run
  // ran one after the other, so they met the same machine)
  std::vector<double> learned_ratios;
  for (int run = 0; run < options.runs; ++run) learned_ratios.push_back(figures[3].wall[run] / figures[2].wall[run]);
  const double learned_ratio = base::median(learned_ratios);
  if (options.json) {
    nlohmann::json out{{"runs", options.runs}, {"simulated_seconds", simulated}, {"learned_kick_cost", learned_ratio}};
    for (const Figure& f : figures) {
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
  for (const Figure& f : figures) {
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
