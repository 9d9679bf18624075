// Learning kick_to's approach on the kick task: deterministic by seed, held out from the
// evaluation starts, and better after training than before it.
#include "learning/kick_learning.h"

#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "learning/approach_learning.h"

namespace teamtune::learning {
namespace {

TEST(KickLearningTest, TheSameSeedGivesTheSamePolicyAndAnotherSeedAnother) {
  const KickTaskConfig task;
  const KickTraining first = train_kick(task, KickLearnerConfig{}, 4, 60);
  const KickTraining again = train_kick(task, KickLearnerConfig{}, 4, 60);
  const KickTraining other = train_kick(task, KickLearnerConfig{}, 5, 60);
  EXPECT_EQ(agent::kick_policy_to_json(first.policy), agent::kick_policy_to_json(again.policy));
  EXPECT_NE(agent::kick_policy_to_json(first.policy), agent::kick_policy_to_json(other.policy));
  ASSERT_EQ(first.episodes.size(), 60U);
  for (const KickTrainingEpisode& e : first.episodes) {
    const bool kicked = e.outcome == KickOutcome::kKicked;
    EXPECT_DOUBLE_EQ(e.cost, e.seconds + (kicked ? 0.0 : KickLearnerConfig{}.failure_penalty));
    EXPECT_GE(e.decisions, 0);
  }
  EXPECT_EQ(first.policy.training["seed"], 4);
  EXPECT_EQ(first.policy.training["episodes"], 60);
  EXPECT_EQ(first.policy.training["learner"]["reinforce"]["actions"], 2);
}

// Training episodes come from streams the evaluation never uses: the first training start
// is not the first held-out start.
TEST(KickLearningTest, TrainingStartsAreNotTheHeldOutStarts) {
  base::Random training(episode_seed(1, StreamPurpose::kKickTrainingStarts, 0));
  base::Random held_out(episode_seed(1, StreamPurpose::kKickStarts, 0));
  const KickTaskConfig task;
  EXPECT_NE(draw_kick_start(task, training).ball, draw_kick_start(task, held_out).ball);
}

// The untrained policy's mean action is 0 everywhere: the learned kick's plan as it is,
// stopping over one vision interval. Training adds little to that plan (docs/LEARNING.md,
// "The learned kick": 0.02-0.06 s on 1 000 starts), but it must not take from it: the
// compiled-in policy, 20 000 episodes of seed 1, against it on held-out rolling starts.
TEST(KickLearningTest, TheCompiledInPolicyKicksRollingBallsSoonerThanTheUntrainedOneAsOften) {
  const KickTaskConfig task;
  const auto untrained = std::make_shared<const agent::KickPolicy>(train_kick(task, KickLearnerConfig{}, 2, 0).policy);
  const KickSummary before = summarise(evaluate_kick_policy(task, untrained, 9, 200));
  const KickSummary after = summarise(evaluate_kick_policy(task, agent::builtin_kick_policy(), 9, 200));
  EXPECT_LT(after.mean_time_to_kick, before.mean_time_to_kick)
      << before.mean_time_to_kick << " s -> " << after.mean_time_to_kick << " s";
  EXPECT_GE(after.success_rate, before.success_rate - 0.03) << before.success_rate << " -> " << after.success_rate;
}

}  // namespace
}  // namespace teamtune::learning
