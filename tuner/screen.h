// Screening of many weights at once by Morris' elementary effects (Morris 1991, with the
// mu* of Campolongo, Cariboni & Saltelli 2007; docs/ANALYSIS.md, "Screening"). No Debian
// package offers the method (SALib is Python and not packaged), so the design and the
// effects are written here; both are a few loops.
//
// The design: r trajectories in the unit cube [0, 1]^k on a grid of p levels. Each starts
// at a random grid point and moves every coordinate once, in a random order, by
// delta = p / (2 (p - 1)) up or down (so it stays in the cube): k + 1 points, of which
// consecutive ones differ in one coordinate. The effect of coordinate i in trajectory t
// is (f(after) - f(before)) / (+-delta): per unit of the coordinate's range.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "db/reader.h"
#include "tuner/run_config.h"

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

struct ElementaryEffects {
  int coordinate = 0;
  int effects = 0;         // trajectories whose two points of this coordinate were both evaluated
  double mu = 0;           // mean effect
  double mu_star = 0;      // mean |effect|: the ranking
  double sigma = 0;        // standard deviation of the effects (interaction or curvature)
  double mu_star_se = 0;   // standard error of mu* over the trajectories
};

// The effects of the evaluated points: values[n] is point n's (a prefix of the design's
// points may be given, as a screen that is still running has). One entry per coordinate,
// in coordinate order.
// A failed trial (a value that is not finite) gives no effect to either of its steps.
std::vector<ElementaryEffects> elementary_effects(const MorrisDesign& design, const std::vector<double>& values);

// A stored screen's effects per weight, highest mu* first (ties in coordinate order), from
// its trials' objectives in number order (those stored so far).
struct ScreenRow {
  std::string situation;
  std::string goal;
  ElementaryEffects effects;
  int rank = 0;
};
std::vector<ScreenRow> stored_screen(const db::Reader& reader, std::int64_t run_id, const RunConfig& config);

}  // namespace teamtune::tuner
