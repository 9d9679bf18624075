// Measurements of the agent's world model and skills against simulator truth, for
// `teamtune skills`, the tests and docs/AGENT.md. The agents under test see only
// their percepts; only the lab, outside them, reads the simulator.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "simcore/match_config.h"

namespace teamtune::measure {

struct LocalisationReport {
  double noise = 1;            // vision noise multiplier
  long samples = 0;            // percepts compared
  double rms_error = 0;        // m, |estimated - true| own position at the percept's time
  double estimated_noise = 0;  // the agents' own estimate of the noise multiplier (mean)
};

struct BallTrackingReport {
  long velocity_samples = 0;
  double velocity_rms_error = 0;      // m/s, from 0.5 s after the last touch
  long prediction_samples = 0;
  double prediction_median_error = 0; // m, position predicted 1 s ahead (no touch in between)
};

struct KickToReport {
  bool rolling = false;        // the ball rolling at up to 3 m/s at the start
  int trials = 0;
  int kicked = 0;              // trials in which the kick happened within the time limit
  int on_target = 0;           // the ball passed within 1.5 m of the target
  double mean_time_to_kick = 0;  // s, over the trials that kicked
};

struct InterceptReport {
  int trials = 0;
  int intercepted = 0;          // the player got the ball within reach
  double mean_time = 0;         // s, over the successful trials
};

// Full chaser-vs-chaser matches with vision noise x `noise`: every left field player
// also runs the complete agent's world model on its percepts and commands, which is
// compared with the truth at every percept (the matches do not depend on it).
LocalisationReport localisation(double noise, int matches, double half_seconds);
// The same matches: the world model's ball velocity and 1 s prediction.
BallTrackingReport ball_tracking(double noise, int matches, double half_seconds);
// `trials` random scenes: a player 1-5 m from the ball kicks it to a target 5-25 m away.
KickToReport kick_to(int trials, bool rolling, std::uint64_t seed);
// `trials` random scenes: a ball rolling at 2-5 m/s passes within 2.5 m of a player.
InterceptReport intercept(int trials, std::uint64_t seed);

// Measures the kick table: rest distance for each vertical angle and power, mean over
// `seeds` kicks each (the document agent/data/kick_calibration.json holds).
nlohmann::json calibrate_kicks(int seeds);

}  // namespace teamtune::measure
