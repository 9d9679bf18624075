// How fast matches play, for `teamtune bench` (docs/PERFORMANCE.md): full matches of each
// reference team against itself, and the physics floor of the same simulated time
// (simcore/physics_floor.h), interleaved run by run so that a noisy neighbour affects
// every figure alike.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "simcore/match_config.h"

namespace teamtune::measure {

struct SpeedFigure {
  std::string name;          // "chaser vs chaser match", ..., "physics only"
  std::vector<double> wall;  // s, one per run

  double median_wall() const;
};

struct SpeedReport {
  // chaser, simple, mrb and mrb-learned against themselves, then the physics alone
  std::vector<SpeedFigure> figures;
  double simulated_seconds = 0;  // of one match
  // what the learned kick costs: the median of each run's mrb-learned / mrb wall time (the
  // two matches of a run ran one after the other, so they met the same machine)
  double learned_kick_cost = 0;
};

// `runs` runs, run r on seed r + 1; `after_run` (may be empty) is told each finished run's
// number, from 1.
SpeedReport measure_speed(const simcore::MatchConfig& config, int runs, const std::function<void(int run)>& after_run);

}  // namespace teamtune::measure
