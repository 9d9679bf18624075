// The design of a screen, Morris' elementary effects (Morris 1991, with the mu* of
// Campolongo, Cariboni & Saltelli 2007; docs/ANALYSIS.md, "Screening"), whose points a
// SCREEN run plays as trials; the effects are computed from them in analysis/screen.h. No
// Debian package offers the method (SALib is Python and not packaged), so the design and
// the effects are written here; both are a few loops.
//
// The design: r trajectories in the unit cube [0, 1]^k on a grid of p levels. Each starts
// at a random grid point and moves every coordinate once, in a random order, by
// delta = p / (2 (p - 1)) up or down (so it stays in the cube): k + 1 points, of which
// consecutive ones differ in one coordinate. The effect of coordinate i in trajectory t
// is (f(after) - f(before)) / (+-delta): per unit of the coordinate's range.
#pragma once

#include <cstdint>
#include <vector>

namespace teamtune::tuner {

struct MorrisStep {
  int coordinate = 0;  // the coordinate this point moved from the previous one
  int direction = 1;   // +1 up, -1 down
};

struct MorrisDesign {
  int dimension = 0;
  int trajectories = 0;
  int levels = 4;
  double delta = 0;
  std::vector<std::vector<double>> points;  // r (k + 1) points in [0, 1]^k, trajectory by trajectory
  std::vector<MorrisStep> steps;            // per point, what it moved (a trajectory's first point: none)
};

// Deterministic by `seed` (an owned stream; docs/DETERMINISM.md).
// @throws std::invalid_argument for dimension < 1, trajectories < 2, levels odd or < 2.
MorrisDesign morris_design(int dimension, int trajectories, int levels, std::uint64_t seed);

}  // namespace teamtune::tuner
