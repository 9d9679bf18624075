// A stored sweep's response (docs/ANALYSIS.md, "Sweeps"): per point and measure — the
// objective and its terms, from the tuned team's side, per match — the mean with its 95 %
// interval, and the same of the point's difference to the reference point (the played
// point nearest the start weights), match by match: every point plays the same matches,
// so the difference is paired. What `teamtune sweep --results` prints and the report draws.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/statistics.h"
#include "db/reader.h"
#include "tuner/run_config.h"

namespace teamtune::analysis {

struct SweepPoint {
  int number = 0;              // trial number: grid point number - 1
  std::int64_t trial_id = 0;
  std::vector<double> x;       // one value per axis
  db::TrialStatus status = db::TrialStatus::kOk;
  int matches = 0;
  std::vector<base::Band> measures;                   // by SweepResponse::measures, per match; empty for a failed trial
  std::vector<std::optional<base::Band>> differences; // the same, minus the reference's, paired
};

struct SweepResponse {
  std::vector<std::string> measures;  // "objective", then the terms it shows
  std::vector<SweepPoint> points;     // the stored ones, by trial number
  std::optional<int> reference;       // its trial number; none before a point was played
};

// @throws std::invalid_argument when the run is not a sweep, or for damaged stored
// statistics (naming the file and match).
SweepResponse stored_sweep(const db::Reader& reader, std::int64_t run_id, const tuner::RunConfig& config);

}  // namespace teamtune::analysis
