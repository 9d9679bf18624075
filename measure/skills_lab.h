// Measurements of the agent's world model and skills against simulator truth, for
// `teamtune skills`, the tests and docs/AGENT.md. The agents under test see only
// their percepts; only the lab, outside them, reads the simulator.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agent/agent.h"
#include "agent/kick_approach.h"
#include "evaluator/individual_action.h"
#include "simcore/match.h"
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

// What a measurement must reach: at most (or at least) `bound`, in `unit`; shares of
// trials in per cent.
struct SkillTarget {
  double bound = 0;
  bool at_most = true;
  const char* unit = "";

  bool met(double value) const { return at_most ? value <= bound : value >= bound; }
  std::string text() const;  // "<= 0.05 m", ">= 80 %"
};

// The skills' targets, which `teamtune skills` prints and the skills' tests hold the
// measurements to (docs/AGENT.md's table quotes them, and a test compares the two).
inline constexpr SkillTarget kLocalisationTarget{0.05, true, " m"};       // LocalisationReport::rms_error, noise x1
inline constexpr SkillTarget kHarshLocalisationTarget{0.5, true, " m"};   // ... noise x10
inline constexpr SkillTarget kBallVelocityTarget{0.3, true, " m/s"};      // BallTrackingReport::velocity_rms_error
inline constexpr SkillTarget kBallPredictionTarget{0.5, true, " m"};      // BallTrackingReport::prediction_median_error
inline constexpr SkillTarget kStillKickToTarget{80, false, " %"};         // KickToReport::on_target of trials, still
inline constexpr SkillTarget kRollingKickToTarget{60, false, " %"};       // ... rolling
inline constexpr SkillTarget kInterceptTarget{90, false, " %"};           // InterceptReport::intercepted of trials
// In the order of the command's rows and the docs' table.
inline constexpr std::array<SkillTarget, 7> kSkillTargets{kLocalisationTarget,  kHarshLocalisationTarget,
                                                          kBallVelocityTarget,  kBallPredictionTarget,
                                                          kStillKickToTarget,   kRollingKickToTarget,
                                                          kInterceptTarget};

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

// The scenes of skill measurements: one player a side, halves of an hour.
simcore::MatchConfig scene_config();
// A complete agent whose decision layer always picks `action`; `kick_approach` (may be
// null) drives kick_to's approach (agent/kick_approach.h).
std::unique_ptr<agent::Agent> fixed_action_agent(const evaluator::IndividualAction& action,
                                                 std::unique_ptr<agent::KickApproach> kick_approach = nullptr);
// A scene in play-on: `player` (left 1) at `player_position`, a passive opponent out of
// the way, the ball at `ball` rolling (without slip) at `velocity`.
std::unique_ptr<simcore::Match> player_and_ball(const simcore::MatchConfig& config, std::uint64_t seed,
                                                std::unique_ptr<agent::Agent> player,
                                                const Eigen::Vector2d& player_position, const Eigen::Vector2d& ball,
                                                const Eigen::Vector2d& velocity);

// Measures the kick table: rest distance for each vertical angle and power, mean over
// `seeds` kicks each (the document agent/data/kick_calibration.json holds).
nlohmann::json calibrate_kicks(int seeds);

}  // namespace teamtune::measure
