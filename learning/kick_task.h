// The approach-and-kick task in the match simulator (docs/LEARNING.md, "The kick task"):
// one complete sphere agent — its own vision and world model, the drive effector with its
// force limit and noise, the 0.1 s action latency, the kick effector's 0.07 m margin and
// its direction rule, the real ball physics — plays kick_to on a ball placed as at a
// start of a kick measured in matches of the default team (learning/data/kick_starts.json,
// docs/learning/kick_starts.sh).
//
// Random streams (docs/DETERMINISM.md): episode i of a run seeded with S draws its start
// from episode_seed(S, kKickStarts, i) and seeds its match (vision and effector noise)
// with episode_seed(S, kKickMatch, i), so every controller evaluated with one seed meets
// the same episodes.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <functional>
#include <span>
#include <vector>

#include "agent/kick_approach.h"
#include "base/random.h"

namespace teamtune::learning {

// A start as measured in a match: the ball's centre distance from the player's centre,
// its speed, and the direction of its motion counter-clockwise from the line player -> ball.
struct MeasuredKickStart {
  double distance = 0;   // m
  double speed = 0;      // m/s
  double direction = 0;  // deg
};

// The table compiled in from learning/data/kick_starts.json.
std::span<const MeasuredKickStart> measured_kick_starts();

struct KickTaskConfig {
  double noise = 1;             // vision noise multiplier (the match config's vision.noise)
  bool still = false;           // the ball at rest at the measured distance (speed 0)
  double still_share = 0;       // else: the share of starts whose ball is at rest, drawn per start
  double time_limit = 15;       // s: no kick by then is a failure
  double target_min = 5;        // m from the ball, uniform in [min, max], uniform direction,
  double target_max = 25;       //   inside the field
  double direction_tolerance = 10;  // deg: a kick succeeds if the ball leaves this close to the target direction
  double on_target_radius = 1.5;  // m: a kick is on target if the ball passes this close to it
  double follow_seconds = 8;    // s after the kick to see whether it is on target

  // What shapes a training episode (all but the on-target judgement, which training
  // skips): the kick policy's training.task and a learning run's config.
  nlohmann::json to_json() const;
};

// One episode's start, world frame (the left team's): the player at rest.
struct KickStart {
  Eigen::Vector2d player = Eigen::Vector2d::Zero();
  Eigen::Vector2d ball = Eigen::Vector2d::Zero();
  Eigen::Vector2d ball_velocity = Eigen::Vector2d::Zero();
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
};

// A measured start drawn uniformly from the table, placed at a uniform spot and
// orientation on the field (player within |x| <= 30, |y| <= 20; the ball and the target
// within |x| <= 48, |y| <= 30, drawn again until they are).
KickStart draw_kick_start(const KickTaskConfig& config, base::Random& random);

// kKicked: a kick took effect and sent the ball within direction_tolerance of the target
// direction; kMisdirected: it took effect but sent the ball elsewhere.
enum class KickOutcome { kKicked, kMisdirected, kTimeLimit, kBallOut };
// "kicked", "misdirected", "time_limit", "ball_out" (the database's episode stats)
const char* kick_outcome_name(KickOutcome outcome);

struct KickEpisode {
  KickOutcome outcome = KickOutcome::kTimeLimit;
  double seconds = 0;       // s from the start to the kick taking effect (or to the end)
  double direction_error = 0;  // deg, between the ball's way in the 0.2 s after the kick and the target direction
  bool on_target = false;   // kicked, and the ball passed within on_target_radius of the target
};

// One episode of the agent's kick_to from `start`, its approach driven by `approach` (null:
// the hand-coded one); `match_seed` seeds the scene's noise. `judge_target`: follow the
// ball after the kick to decide on_target.
KickEpisode run_kick_episode(const KickTaskConfig& config, const KickStart& start, std::uint64_t match_seed,
                             bool judge_target = true, std::unique_ptr<agent::KickApproach> approach = nullptr);

struct KickSummary {
  int episodes = 0;
  int kicked = 0;         // towards the target (success)
  int misdirected = 0;
  int on_target = 0;
  int time_limit = 0;
  int ball_out = 0;
  double success_rate = 0;         // kicked / episodes
  double mean_direction_error = 0; // deg, over the kicks that took effect
  double on_target_rate = 0;       // on target / episodes
  double mean_time_to_kick = 0;    // s, over the kicked episodes
  double median_time_to_kick = 0;  // s

  nlohmann::json to_json() const;
};

KickSummary summarise(const std::vector<KickEpisode>& episodes);

// A lower bound on any approach's time to kick from a still-ball start (s): the agent's
// first command takes effect after 0.4 s (its first percept at 0.2 s, its first action
// 0.2 s later with the latency), then the shortest way from the player's centre to the
// spot behind the ball where a kick towards the target is in reach (round the ball where
// the straight line would cross it), at top speed, plus the time constant of starting
// from rest; no braking, no lining up, no noise.
double still_kick_floor(const KickStart& start);
// The mean of still_kick_floor over the still-ball starts of `episodes` held-out episodes
// (seed `seed`) where `kicked` (one per episode, e.g. a controller's results) is a success.
double mean_still_kick_floor(const KickTaskConfig& config, std::uint64_t seed, const std::vector<KickEpisode>& kicked);

// `episodes` held-out episodes (the evaluation streams of `seed`), in order, with the
// approach `make_approach()` returns for each (it may return null: the hand-coded one).
std::vector<KickEpisode> evaluate_kick(const KickTaskConfig& config, std::uint64_t seed, int episodes,
                                       const std::function<std::unique_ptr<agent::KickApproach>()>& make_approach);
// ... of the hand-coded kick_to.
std::vector<KickEpisode> evaluate_hand_coded_kick(const KickTaskConfig& config, std::uint64_t seed, int episodes);

}  // namespace teamtune::learning
