// Learning kick_to's approach on the kick task (docs/LEARNING.md, "The learned kick"): the
// learner of the approach task, ReinforceGng (REINFORCE with the extended Growing Neural
// Gas, actor and critic), on the six kick features of agent/kick_approach.h with a
// two-component action (a turn of the swing's waypoint and how hard to stop), trained
// on episodes of the kick task in the match simulator.
//
// Per episode: every cycle the player is approaching, the learner sees the features and
// samples an action; its reward is minus the seconds since its last action, plus the
// change of the shaping potential (agent::kick_shaping_potential); the episode's last
// reward adds minus the failure penalty when no kick took effect. Training episodes draw
// their starts and noise from streams held-out evaluation never uses (purposes 23-26 of
// learning/approach_learning.h).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "agent/kick_policy.h"
#include "learning/kick_task.h"
#include "learning/reinforce_gng.h"

namespace teamtune::learning {

// ReinforceGng's settings for the kick features: six inputs, two action components, at
// most 300 nodes, narrow RBFs.
ReinforceGngConfig kick_reinforce_defaults();

struct KickLearnerConfig {
  double shaping = 1.0;           // weight of the shaping potential
  double failure_penalty = 10.0;  // s, extra cost of an episode without a kick
  ReinforceGngConfig reinforce = kick_reinforce_defaults();

  nlohmann::json to_json() const;
  void check(const std::string& source) const;
};

struct KickTrainingEpisode {
  int episode = 0;
  KickOutcome outcome = KickOutcome::kTimeLimit;
  double seconds = 0;   // s, to the kick or the end
  double cost = 0;      // seconds, plus the penalty on a failure
  int decisions = 0;    // actions the learner chose
  int nodes = 0;        // GNG nodes after the episode
  std::uint64_t seed = 0;  // the episode's start seed (episode_seed of kKickTrainingStarts)
};

struct KickTraining {
  agent::KickPolicy policy;
  std::vector<KickTrainingEpisode> episodes;
};

using KickTrainingProgress = std::function<void(const KickTrainingEpisode&)>;

// Trains a new ReinforceGng for `episodes` episodes of `task` with `seed`; the policy's
// "training" holds the seed, the episodes, the task and the learner.
KickTraining train_kick(const KickTaskConfig& task, const KickLearnerConfig& learner, std::uint64_t seed, int episodes,
                        const KickTrainingProgress& progress = {});

// Held-out episodes of `task` (seeded with `seed`) played with `policy`'s mean action.
std::vector<KickEpisode> evaluate_kick_policy(const KickTaskConfig& task, std::shared_ptr<const agent::KickPolicy> policy,
                                              std::uint64_t seed, int episodes);

}  // namespace teamtune::learning
