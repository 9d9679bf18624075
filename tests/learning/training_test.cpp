// The documented result (docs/LEARNING.md): trained with seed 1 for 10 000 episodes, the
// greedy policy kicks in >= 90 % of 1 000 held-out episodes without noise and >= 80 %
// with noise 1, side by side with the hand-coded controller, with a bounded network.
// The same runs as `teamtune learn approach --episodes 10000 --seed 1 [--noise 1]`.
#include <gtest/gtest.h>

#include <iostream>

#include "learning/approach_learning.h"
#include "learning/hand_coded_controller.h"

namespace teamtune::learning {
namespace {

struct Result {
  EvaluationSummary learned;
  EvaluationSummary hand_coded;
  int nodes = 0;
};

Result train_and_evaluate(double noise) {
  ApproachTaskConfig task;
  task.noise.level = noise;
  const ApproachLearnerConfig learner;
  const TrainingRun run = train_approach(task, learner, 1, 10000);
  const Controller hand_coded = [&task](const Observation& o) { return hand_coded_action(o, task); };
  Result result;
  result.learned = summarise(evaluate_controller(task, run.policy.greedy(), 1, 1000));
  result.hand_coded = summarise(evaluate_controller(task, hand_coded, 1, 1000));
  result.nodes = run.policy.network.network().size();
  std::cout << "noise " << noise << ": learned " << result.learned.success_rate << " kicked, "
            << result.learned.mean_time_to_kick << " s; hand-coded " << result.hand_coded.success_rate << " kicked, "
            << result.hand_coded.mean_time_to_kick << " s; " << result.nodes << " nodes\n";
  EXPECT_LE(result.nodes, learner.reinforce.gng.max_nodes);
  EXPECT_GT(result.nodes, 2);
  return result;
}

TEST(LearningTrainingTest, WithoutNoiseKicksInAtLeastNinetyPercentOfHeldOutEpisodes) {
  const Result result = train_and_evaluate(0);
  EXPECT_GE(result.learned.success_rate, 0.90);
  EXPECT_GE(result.hand_coded.success_rate, 0.90);
  EXPECT_GT(result.learned.mean_time_to_kick, 0);
}

TEST(LearningTrainingTest, WithNoiseKicksInAtLeastEightyPercentOfHeldOutEpisodes) {
  const Result result = train_and_evaluate(1);
  EXPECT_GE(result.learned.success_rate, 0.80);
  EXPECT_GE(result.hand_coded.success_rate, 0.80);
  EXPECT_GT(result.learned.mean_time_to_kick, 0);
}

}  // namespace
}  // namespace teamtune::learning
