#include "learning/approach_learning.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "base/field_error.h"
#include "base/json_fields.h"
#include "base/statistics.h"
#include "base/text.h"

namespace teamtune::learning {

std::uint64_t episode_seed(std::uint64_t run_seed, StreamPurpose purpose, int episode) {
  // 63 bits, so that a database (signed 64-bit integers) stores it exactly
  return base::derive_seed(base::derive_seed(run_seed, static_cast<std::uint64_t>(purpose)),
                              static_cast<std::uint64_t>(episode)) >>
         1;
}

Features approach_features(const Observation& observation, const ApproachTaskConfig& task,
                           const FeatureScales& scales) {
  const Observation seen = scales.predict ? predict_meeting(observation, task) : observation;
  const KickGeometry geometry = kick_geometry(seen, task);
  const double distance = seen.ball.norm();
  const Eigen::Vector2d along = distance > 1e-12 ? Eigen::Vector2d(seen.ball / distance) : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d across(-along.y(), along.x());
  const double gap = std::max(geometry.gap, 0.0);
  const double speed = scales.speed_weight / scales.speed;
  return {gap / (gap + scales.gap), geometry.ball_angle / std::numbers::pi, geometry.target_angle / std::numbers::pi,
          speed * seen.ball_velocity.dot(along), speed * seen.ball_velocity.dot(across)};
}

double shaping_potential(const Observation& observation, const ApproachTaskConfig& task) {
  const KickGeometry geometry = kick_geometry(observation, task);
  const double kick_distance = task.robot_radius + task.ball_radius + task.kick_margin;
  return -(std::max(geometry.gap, 0.0) + kick_distance * std::abs(geometry.target_angle) +
           0.5 * task.wheel_base * std::abs(geometry.ball_angle)) /
         task.max_wheel_speed;
}

ReinforceGngConfig approach_reinforce_defaults() {
  ReinforceGngConfig config;
  config.gng.dimension = kFeatureCount;
  config.gng.max_nodes = 300;
  config.gng.width_factor = 0.5;
  return config;
}

namespace {

template <class Fields, class Config>
void bind(Fields& f, Config& c) {
  f.section("features", [&] {
    f.field("gap", c.features.gap);
    f.field("speed", c.features.speed);
    f.field("speed_weight", c.features.speed_weight);
    f.field("predict", c.features.predict);
  });
  f.field("shaping", c.shaping);
  f.section("reinforce", [&] { bind_fields(f, c.reinforce); });
}

}  // namespace

void bind_fields(base::JsonReader& fields, ApproachLearnerConfig& config) { bind(fields, config); }
void bind_fields(base::JsonWriter& fields, const ApproachLearnerConfig& config) { bind(fields, config); }

ApproachLearnerConfig ApproachLearnerConfig::from_json(const nlohmann::json& document, const std::string& source) {
  ApproachLearnerConfig config = base::read_document<ApproachLearnerConfig>(document, source);
  config.check(source);
  return config;
}

nlohmann::json ApproachLearnerConfig::to_json() const {
  return base::write_document(*this);
}

void ApproachLearnerConfig::check(const std::string& source, std::string_view prefix) const {
  const auto fail = [&](std::string_view key, double value, std::string_view reason) {
    return base::field_error(source, std::string(prefix) + std::string(key), base::exact_text(value), reason);
  };
  // the features divide by gap and speed and multiply by speed_weight: bounded, so that
  // they stay finite (features.speed 1e-300 made them overflow)
  const auto in_range = [&](const char* key, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi)) throw fail(key, value, base::bounds_rule(base::Bounds{lo, hi}));
  };
  in_range("shaping", shaping, 0, 100);
  in_range("features.gap", features.gap, 1e-3, 1e3);
  in_range("features.speed_weight", features.speed_weight, 0, 100);
  in_range("features.speed", features.speed, 1e-3, 1e3);
  reinforce.check(source, std::string(prefix) + "reinforce.");
  if (reinforce.gng.dimension != kFeatureCount) {
    throw fail("reinforce.gng.dimension", reinforce.gng.dimension,
               "must be " + std::to_string(kFeatureCount) + " (the approach features)");
  }
  if (reinforce.actions != 1) {
    throw fail("reinforce.actions", reinforce.actions, "must be 1 (the approach's action is one wheel-speed difference)");
  }
}

Controller ApproachPolicy::greedy() const {
  return [this](const Observation& observation) {
    const Features x = approach_features(observation, task, learner.features);
    return network.evaluate(x).mean;
  };
}

EpisodeRecord run_episode(const ApproachTaskConfig& task, const Controller& controller, const ApproachState& start,
                          std::uint64_t noise_seed, std::vector<ApproachState>* trajectory) {
  ApproachEpisode episode(task, start, noise_seed);
  episode.record_into(trajectory);
  EpisodeRecord record;
  while (!episode.finished()) {
    const StepResult step = episode.step(controller(episode.observe()));
    record.cost -= step.reward;
    ++record.decisions;
  }
  record.outcome = episode.outcome();
  record.seconds = episode.seconds();
  if (record.outcome == Outcome::kKicked) {
    const KickGeometry geometry = kick_geometry(observe_exactly(episode.state()), task);
    record.kick_error = std::abs(geometry.target_angle) * 180.0 / std::numbers::pi;
  }
  return record;
}

TrainingRun train_approach(const ApproachTaskConfig& task, const ApproachLearnerConfig& learner, std::uint64_t seed,
                           int episodes, const std::function<void(const EpisodeRecord&)>& progress) {
  task.check("approach task");
  if (learner.reinforce.gng.dimension != kFeatureCount) {
    throw std::invalid_argument("approach learner: reinforce.gng.dimension must be " + std::to_string(kFeatureCount));
  }
  TrainingRun run{ApproachPolicy{task, learner,
                                 ReinforceGng(learner.reinforce, base::derive_seed(seed, static_cast<std::uint64_t>(
                                                                                                StreamPurpose::kNetwork))),
                                 seed, episodes, ""},
                  {}};
  run.episodes.reserve(static_cast<std::size_t>(std::max(episodes, 0)));
  ReinforceGng& network = run.policy.network;
  const ApproachTaskConfig& run_task = run.policy.task;
  base::Random exploration(base::derive_seed(seed, static_cast<std::uint64_t>(StreamPurpose::kExploration)));
  for (int i = 0; i < episodes; ++i) {
    EpisodeRecord record;
    record.episode = i;
    record.seed = episode_seed(seed, StreamPurpose::kTrainingStarts, i);
    base::Random starts(record.seed);
    ApproachEpisode episode(run_task, draw_start(run_task, starts), episode_seed(seed, StreamPurpose::kTrainingNoise, i));
    Observation observation = episode.observe();
    double potential = learner.shaping * shaping_potential(observation, run_task);
    network.begin_episode(approach_features(observation, run_task, learner.features));
    while (!episode.finished()) {
      const StepResult step = episode.step(network.sample_action(exploration));
      record.cost -= step.reward;
      ++record.decisions;
      if (episode.finished()) {
        network.learn(step.reward - potential, {});
      } else {
        observation = episode.observe();
        const double next_potential = learner.shaping * shaping_potential(observation, run_task);
        network.learn(step.reward + next_potential - potential,
                      approach_features(observation, run_task, learner.features));
        potential = next_potential;
      }
    }
    network.end_episode();
    record.outcome = episode.outcome();
    record.seconds = episode.seconds();
    if (record.outcome == Outcome::kKicked) {
      const KickGeometry geometry = kick_geometry(observe_exactly(episode.state()), run_task);
      record.kick_error = std::abs(geometry.target_angle) * 180.0 / std::numbers::pi;
    }
    record.nodes = network.network().size();
    run.episodes.push_back(record);
    if (progress) progress(record);
  }
  return run;
}

std::vector<EpisodeRecord> evaluate_controller(const ApproachTaskConfig& task, const Controller& controller,
                                               std::uint64_t seed, int episodes) {
  task.check("approach task");
  std::vector<EpisodeRecord> records;
  records.reserve(static_cast<std::size_t>(std::max(episodes, 0)));
  for (int i = 0; i < episodes; ++i) {
    const std::uint64_t start_seed = episode_seed(seed, StreamPurpose::kEvaluationStarts, i);
    base::Random starts(start_seed);
    EpisodeRecord record = run_episode(task, controller, draw_start(task, starts),
                                       episode_seed(seed, StreamPurpose::kEvaluationNoise, i));
    record.episode = i;
    record.seed = start_seed;
    records.push_back(record);
  }
  return records;
}

EvaluationSummary summarise(const std::vector<EpisodeRecord>& records) {
  EvaluationSummary summary;
  summary.episodes = static_cast<int>(records.size());
  std::vector<double> times;
  double kick_error_sum = 0;
  for (const EpisodeRecord& record : records) {
    switch (record.outcome) {
      case Outcome::kKicked:
        ++summary.kicked;
        times.push_back(record.seconds);
        kick_error_sum += record.kick_error;
        break;
      case Outcome::kTimeLimit: ++summary.time_limit; break;
      case Outcome::kBallLeftRegion: ++summary.ball_left_region; break;
      case Outcome::kRunning: break;
    }
  }
  if (summary.episodes > 0) summary.success_rate = static_cast<double>(summary.kicked) / summary.episodes;
  if (!times.empty()) {
    summary.mean_time_to_kick = base::mean(times);
    summary.mean_kick_error = kick_error_sum / static_cast<double>(times.size());
    summary.median_time_to_kick = base::median(times);
  }
  return summary;
}

nlohmann::json EvaluationSummary::to_json() const {
  return {{"episodes", episodes},
          {"kicked", kicked},
          {"time_limit", time_limit},
          {"ball_left_region", ball_left_region},
          {"success_rate", success_rate},
          {"mean_time_to_kick", mean_time_to_kick},
          {"median_time_to_kick", median_time_to_kick},
          {"mean_kick_error", mean_kick_error}};
}

}  // namespace teamtune::learning
