// A screen's elementary effects (docs/ANALYSIS.md, "Screening"): Morris' effects of every
// weight of a screen's design (tuner/morris.h), from the objectives of its stored trials.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "db/reader.h"
#include "tuner/morris.h"
#include "tuner/run_config.h"

namespace teamtune::analysis {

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
std::vector<ElementaryEffects> elementary_effects(const tuner::MorrisDesign& design, const std::vector<double>& values);

// A stored screen's effects per weight, highest mu* first (ties in coordinate order), from
// its trials' objectives in number order (those stored so far).
struct ScreenRow {
  std::string situation;
  std::string goal;
  ElementaryEffects effects;
  int rank = 0;
};
std::vector<ScreenRow> stored_screen(const db::Reader& reader, std::int64_t run_id, const tuner::RunConfig& config);

}  // namespace teamtune::analysis
