// One full decision of the mrb decision layer (classify, generate, predict and rate every
// candidate) on world situations recorded from a real match.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "agent/mrb_team.h"
#include "agent/team.h"
#include "evaluator/evaluator.h"
#include "simcore/match.h"

namespace {

using namespace teamtune;

// An mrb player that also keeps every world situation it decided on.
class Recorder final : public agent::Agent {
 public:
  explicit Recorder(std::vector<evaluator::WorldSituation>& out)
      : out_(out), inner_(std::make_unique<agent::MrbDecider>(evaluator::Weights::defaults())) {}
  agent::Commands think(const agent::Percept& p) override {
    agent::Commands c = inner_.think(p);
    if (inner_.world_model().has_seen() && p.game.play_mode != agent::PlayMode::kBeforeKickOff) {
      out_.push_back(agent::world_situation(inner_.world_model(), inner_.decision_report().previous_action,
                                                 agent::decision_instant(inner_.world_model().action_time())));
    }
    return c;
  }

 private:
  std::vector<evaluator::WorldSituation>& out_;
  agent::PlayerAgent inner_;
};

const std::vector<evaluator::WorldSituation>& recorded() {
  static const std::vector<evaluator::WorldSituation> situations = [] {
    std::vector<evaluator::WorldSituation> out;
    simcore::MatchConfig config;
    config.referee.half_seconds = 60;
    simcore::Match::AgentList left;
    simcore::Match::AgentList right;
    const agent::TeamSpec mrb = agent::parse_team_spec("mrb");
    const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
    for (int unum = 1; unum <= config.player.per_team; ++unum) {
      left.push_back(unum == 7 || unum == 10 ? std::unique_ptr<agent::Agent>(std::make_unique<Recorder>(out))
                                             : agent::make_agent(mrb, unum));
      right.push_back(agent::make_agent(chaser, unum));
    }
    simcore::Match match(config, 3, std::move(left), std::move(right), "mrb", "chaser");
    match.run();
    return out;
  }();
  return situations;
}

void BM_Decision(benchmark::State& state) {
  const auto& situations = recorded();
  const evaluator::Weights& weights = evaluator::Weights::defaults();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluator::decide(situations[i], weights));
    i = (i + 1) % situations.size();
  }
  state.counters["situations"] = static_cast<double>(situations.size());
}
BENCHMARK(BM_Decision)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
