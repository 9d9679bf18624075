#include "measure/speed.h"

#include <cstdint>

#include "agent/team.h"
#include "base/statistics.h"
#include "measure/play_match.h"
#include "simcore/physics_floor.h"

namespace teamtune::measure {

double SpeedFigure::median_wall() const { return base::median(wall); }

SpeedReport measure_speed(const simcore::MatchConfig& config, int runs, const std::function<void(int run)>& after_run) {
  const std::vector<std::string> teams{"chaser", "simple", "mrb", "mrb-learned"};
  SpeedReport report;
  for (const std::string& team : teams) report.figures.push_back({team + " vs " + team + " match", {}});
  report.figures.push_back({"physics only", {}});
  for (int run = 0; run < runs; ++run) {
    const auto seed = static_cast<std::uint64_t>(run + 1);
    for (std::size_t t = 0; t < teams.size(); ++t) {
      const agent::TeamSpec spec = agent::parse_team_spec(teams[t]);
      const simcore::MatchResult result = play_match(config, seed, spec, spec).result;
      report.simulated_seconds = result.simulated_seconds;
      report.figures[t].wall.push_back(result.wall_seconds);
    }
    report.figures.back().wall.push_back(simcore::physics_floor(config, report.simulated_seconds, seed).wall_seconds);
    if (after_run) after_run(run + 1);
  }
  std::vector<double> learned_ratios;
  for (int run = 0; run < runs; ++run) {
    learned_ratios.push_back(report.figures[3].wall[static_cast<std::size_t>(run)] /
                             report.figures[2].wall[static_cast<std::size_t>(run)]);
  }
  report.learned_kick_cost = base::median(learned_ratios);
  return report;
}

}  // namespace teamtune::measure
