// Learning the approach task with ReinforceGng, and evaluating controllers on it.
//
// Random streams (docs/DETERMINISM.md): a run seeded with S draws episode i's start from
// derive_seed(derive_seed(S, purpose), i) and its noise likewise, so an episode does not
// depend on what happened in the episodes before it; training and evaluation use
// different purposes, so evaluation episodes are held out from training by construction,
// and every controller evaluated with the same seed meets the same episodes.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "learning/approach_task.h"
#include "learning/reinforce_gng.h"

namespace teamtune::learning {

enum class StreamPurpose : std::uint64_t {
  kTrainingStarts = 1,
  kTrainingNoise = 2,
  kExploration = 3,
  kNetwork = 4,
  kEvaluationStarts = 11,
  kEvaluationNoise = 12,
  kKickStarts = 21,     // the kick task (learning/kick_task.h): held-out episodes
  kKickMatch = 22,
  kKickTrainingStarts = 23,  // ... training episodes (learning/kick_learning.h)
  kKickTrainingMatch = 24,
  kKickExploration = 25,
  kKickNetwork = 26,
};

// The seed of episode `episode`'s stream `purpose` in a run seeded with `run_seed`; < 2^63.
std::uint64_t episode_seed(std::uint64_t run_seed, StreamPurpose purpose, int episode);

// The learner's view of an observation: five features, each about [-1, 1].
inline constexpr int kFeatureCount = 5;
using Features = std::array<double, kFeatureCount>;

struct FeatureScales {
  double gap = 1.0;      // m: the gap feature is d^B / (d^B + gap), finer near the ball
  double speed = 1.0;    // m/s per feature unit of the ball's radial and tangential speed
  double speed_weight = 0.3;  // the speed features are multiplied by this (0 drops them)
  bool predict = true;   // describe the ball where the robot can meet it (predict_meeting)
};

// (d^B / (d^B + gap), alpha^B / pi, a^T / pi, w v_radial / speed, w v_tangential / speed):
// the kick condition's distance and angles (the 2005 team description, Fig. 2a) and the
// ball's velocity along and across the line robot -> ball.
Features approach_features(const Observation& observation, const ApproachTaskConfig& task,
                           const FeatureScales& scales);

// The potential of potential-based reward shaping (Ng, Harada & Russell 1999): minus a
// rough estimate of the seconds still needed to kick, from what the robot sees: close the
// gap, go round the ball at kick distance to the line behind it, turn to face it,
//   Phi = -(max(d^B, 0) + r_kick |a^T| + (wheel_base / 2) |alpha^B|) / v_max,
// with r_kick = robot_radius + ball_radius + kick_margin. The learner is rewarded
// r + Phi(x') - Phi(x) (Phi = 0 at the end of an episode): the total differs from the
// task's return only by -Phi(x0), so the best policy stays the same.
double shaping_potential(const Observation& observation, const ApproachTaskConfig& task);

// ReinforceGng's settings for the approach features (docs/LEARNING.md): five inputs, at
// most 300 nodes, narrow RBFs (half the mean edge length).
ReinforceGngConfig approach_reinforce_defaults();

struct ApproachLearnerConfig {
  FeatureScales features;
  double shaping = 1.0;  // weight of the shaping potential; 0 learns from the task's reward alone
  ReinforceGngConfig reinforce = approach_reinforce_defaults();

  static ApproachLearnerConfig from_json(const nlohmann::json& document, const std::string& source);
  nlohmann::json to_json() const;
  // `prefix` goes before the keys in messages (e.g. "learner." inside a policy file).
  void check(const std::string& source, std::string_view prefix = "") const;
};

// The config's members for base/json_fields.h: one list reads and writes it.
void bind_fields(base::JsonReader& fields, ApproachLearnerConfig& config);
void bind_fields(base::JsonWriter& fields, const ApproachLearnerConfig& config);

struct EpisodeRecord {
  int episode = 0;
  Outcome outcome = Outcome::kRunning;
  double seconds = 0;        // simulated time of the episode
  double cost = 0;           // minus the return: seconds, plus the penalty on a failure
  double kick_error = 0;     // deg, |a^T| at the kick (kicked episodes)
  int decisions = 0;
  int nodes = 0;             // GNG nodes after the episode (training)
  std::uint64_t seed = 0;    // the seed of the episode's start (episode_seed), 0 for a given start
};

using Controller = std::function<double(const Observation&)>;

// A trained approach policy: the task it was trained on, the learner's config and
// network, and how it was trained.
struct ApproachPolicy {
  ApproachTaskConfig task;
  ApproachLearnerConfig learner;
  ReinforceGng network;
  std::uint64_t seed = 0;       // of the training run
  int episodes = 0;             // training episodes
  std::string database_run;     // the learning run's name in a database, if it was stored

  // The greedy controller: the mean action mu(x). Valid while this policy lives.
  Controller greedy() const;
};

struct TrainingRun {
  ApproachPolicy policy;
  std::vector<EpisodeRecord> episodes;
};

// Trains a new ReinforceGng for `episodes` episodes; `progress` (may be empty) is called
// after every episode.
TrainingRun train_approach(const ApproachTaskConfig& task, const ApproachLearnerConfig& learner, std::uint64_t seed,
                           int episodes, const std::function<void(const EpisodeRecord&)>& progress = {});

// Runs one episode from `start` with a controller; records every physics step's state
// into `trajectory` if given.
EpisodeRecord run_episode(const ApproachTaskConfig& task, const Controller& controller, const ApproachState& start,
                          std::uint64_t noise_seed, std::vector<ApproachState>* trajectory = nullptr);

struct EvaluationSummary {
  int episodes = 0;
  int kicked = 0;
  int time_limit = 0;
  int ball_left_region = 0;
  double success_rate = 0;        // kicked / episodes
  double mean_time_to_kick = 0;   // s, over kicked episodes
  double median_time_to_kick = 0; // s
  double mean_kick_error = 0;     // deg, |a^T| at the kick

  nlohmann::json to_json() const;
};

EvaluationSummary summarise(const std::vector<EpisodeRecord>& records);

// `episodes` held-out episodes of `task` (seeded with `seed`), one controller.
std::vector<EpisodeRecord> evaluate_controller(const ApproachTaskConfig& task, const Controller& controller,
                                               std::uint64_t seed, int episodes);

}  // namespace teamtune::learning
