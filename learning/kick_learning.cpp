#include "learning/kick_learning.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "base/field_error.h"
#include "base/json_fields.h"
#include "base/text.h"
#include "learning/approach_learning.h"

namespace teamtune::learning {

// agent/ reads the networks trained here; it cannot see ReinforceGng's layout
static_assert(ReinforceGng::outputs_for(agent::kKickActionCount) == agent::kKickPolicyOutputs,
              "the kick policy file's node outputs are ReinforceGng's");

namespace {

// What the learner's approach and the episode loop share while an episode runs.
struct Learning {
  ReinforceGng* network = nullptr;
  base::Random* exploration = nullptr;
  double shaping = 1;
  bool started = false;
  double last_time = 0;
  double last_potential = 0;
  int decisions = 0;
};

// The approach a training episode's player plays: the learner's sampled action, learning
// from the step before it.
class LearningKickApproach final : public agent::KickApproach {
 public:
  explicit LearningKickApproach(Learning* learning) : learning_(learning) {}
  agent::KickAction act(const agent::KickFeatures& features, const agent::WorldModel& world) override {
    Learning& l = *learning_;
    const double now = world.game().time;
    const double potential = l.shaping * agent::kick_shaping_potential(features, world);
    if (!l.started) {
      l.network->begin_episode(features);
      l.started = true;
    } else {
      l.network->learn(-(now - l.last_time) + potential - l.last_potential, features);
    }
    l.last_time = now;
    l.last_potential = potential;
    ++l.decisions;
    agent::KickAction action{};
    l.network->sample_actions(*l.exploration, action);
    return action;
  }
  // Training plays no snapshots; a copy would learn into the same network.
  std::unique_ptr<agent::KickApproach> clone() const override { return std::make_unique<LearningKickApproach>(*this); }

 private:
  Learning* learning_;
};

}  // namespace

ReinforceGngConfig kick_reinforce_defaults() {
  ReinforceGngConfig config;
  config.gng.dimension = agent::kKickFeatureCount;
  config.gng.max_nodes = 300;
  config.gng.width_factor = 0.5;
  config.actions = agent::kKickActionCount;
  return config;
}

nlohmann::json KickLearnerConfig::to_json() const {
  return {{"shaping", shaping}, {"failure_penalty", failure_penalty}, {"reinforce", reinforce.to_json()}};
}

void KickLearnerConfig::check(const std::string& source) const {
  const auto fail = [&](std::string_view key, double value, std::string_view reason) {
    return base::field_error(source, std::string(key), base::exact_text(value), reason);
  };
  if (!(shaping >= 0)) throw fail("shaping", shaping, "must be >= 0");
  if (!(failure_penalty >= 0)) throw fail("failure_penalty", failure_penalty, "must be >= 0");
  reinforce.check(source, "reinforce.");
  if (reinforce.gng.dimension != agent::kKickFeatureCount) {
    throw fail("reinforce.gng.dimension", reinforce.gng.dimension, "must be 6 (the kick features)");
  }
  if (reinforce.actions != agent::kKickActionCount) {
    throw fail("reinforce.actions", reinforce.actions, "must be 2 (turn and stop horizon)");
  }
}

KickTraining train_kick(const KickTaskConfig& task, const KickLearnerConfig& learner, std::uint64_t seed, int episodes,
                        const KickTrainingProgress& progress) {
  learner.check("kick learner");
  ReinforceGng network(learner.reinforce,
                       base::derive_seed(seed, static_cast<std::uint64_t>(StreamPurpose::kKickNetwork)));
  base::Random exploration(base::derive_seed(seed, static_cast<std::uint64_t>(StreamPurpose::kKickExploration)));
  KickTraining training{agent::KickPolicy{network.network(), {}}, {}};
  training.episodes.reserve(static_cast<std::size_t>(std::max(episodes, 0)));
  for (int i = 0; i < episodes; ++i) {
    const std::uint64_t start_seed = episode_seed(seed, StreamPurpose::kKickTrainingStarts, i);
    base::Random starts(start_seed);
    const KickStart start = draw_kick_start(task, starts);
    Learning learning{&network, &exploration, learner.shaping};
    const KickEpisode episode =
        run_kick_episode(task, start, episode_seed(seed, StreamPurpose::kKickTrainingMatch, i), false,
                         std::make_unique<LearningKickApproach>(&learning));
    const bool kicked = episode.outcome == KickOutcome::kKicked;
    if (learning.started) {
      const double penalty = kicked ? 0.0 : learner.failure_penalty;
      network.learn(-(episode.seconds - learning.last_time) - penalty - learning.last_potential, {});
      network.end_episode();
    }
    KickTrainingEpisode record{i,
                               episode.outcome,
                               episode.seconds,
                               episode.seconds + (kicked ? 0.0 : learner.failure_penalty),
                               learning.decisions,
                               network.network().size(),
                               start_seed};
    training.episodes.push_back(record);
    if (progress) progress(record);
  }
  training.policy.network = network.network();
  training.policy.training = {{"seed", seed},
                              {"episodes", episodes},
                              {"task", task.to_json()},
                              {"learner", learner.to_json()}};
  return training;
}

std::vector<KickEpisode> evaluate_kick_policy(const KickTaskConfig& task, std::shared_ptr<const agent::KickPolicy> policy,
                                              std::uint64_t seed, int episodes) {
  return evaluate_kick(task, seed, episodes,
                       [&policy] { return std::make_unique<agent::PolicyKickApproach>(policy); });
}

}  // namespace teamtune::learning
