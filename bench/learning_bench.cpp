// learning/: training the approach skill (target: 10 000 episodes <= 60 s on one core),
// one learning step of the 300-node network, and 1 000 held-out episodes
// (docs/PERFORMANCE.md, "Learning").
#include <benchmark/benchmark.h>

#include <vector>

#include "learning/approach_learning.h"
#include "learning/hand_coded_controller.h"

namespace teamtune::learning {
namespace {

// the whole `teamtune learn approach --episodes N --seed 1` minus writing the file
void BM_TrainApproach(benchmark::State& state) {
  ApproachTaskConfig task;
  task.noise.level = static_cast<double>(state.range(1));
  const int episodes = static_cast<int>(state.range(0));
  long decisions = 0;
  for (auto _ : state) {
    const TrainingRun run = train_approach(task, ApproachLearnerConfig{}, 1, episodes);
    decisions = 0;
    for (const EpisodeRecord& record : run.episodes) decisions += record.decisions;
    benchmark::DoNotOptimize(run.policy.network.network().size());
  }
  state.counters["episodes_per_s"] = benchmark::Counter(static_cast<double>(episodes), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["decisions"] = static_cast<double>(decisions);
}
BENCHMARK(BM_TrainApproach)
    ->Args({10000, 0})
    ->Args({10000, 1})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// one decision of learning: activations of 300 nodes for the next state, the TD error,
// three traces and three weight updates per node
void BM_ReinforceGngLearningStep(benchmark::State& state) {
  ApproachTaskConfig task;
  const TrainingRun run = train_approach(task, ApproachLearnerConfig{}, 1, 500);  // a grown network
  ReinforceGng network = run.policy.network;
  base::Random random(1);
  std::vector<Features> states;
  for (int i = 0; i < 64; ++i) {
    base::Random starts(static_cast<std::uint64_t>(i));
    states.push_back(approach_features(observe_exactly(draw_start(task, starts)), task, ApproachLearnerConfig{}.features));
  }
  std::size_t i = 0;
  network.begin_episode(states[0]);
  for (auto _ : state) {
    network.sample_action(random);
    network.learn(-0.1, states[++i % states.size()]);
  }
  state.counters["nodes"] = network.network().size();
}
BENCHMARK(BM_ReinforceGngLearningStep);

void BM_EvaluateThousandEpisodes(benchmark::State& state) {
  ApproachTaskConfig task;
  const TrainingRun run = train_approach(task, ApproachLearnerConfig{}, 1, 2000);
  const Controller hand_coded = [&task](const Observation& o) { return hand_coded_action(o, task); };
  const bool learned = state.range(0) == 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluate_controller(task, learned ? run.policy.greedy() : hand_coded, 1, 1000));
  }
  state.SetLabel(learned ? "learned" : "hand-coded");
}
BENCHMARK(BM_EvaluateThousandEpisodes)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace teamtune::learning

BENCHMARK_MAIN();
