// One full decision of the mrb decision layer (classify, generate, predict and rate every
// candidate) on world situations recorded from real matches: every decision of the left
// team's ten field players in a full match (about 30 000), against mrb and against
// chaser. Smaller samples were not representative: two players' 1 200 decisions in a
// short match against chaser gave 7.4 or 11.8 µs depending on the match's noise draws.
#include <benchmark/benchmark.h>

#include <functional>
#include <memory>
#include <vector>

#include "agent/teams/mrb.h"
#include "agent/team.h"
#include "evaluator/evaluator.h"
#include "simcore/match.h"

namespace {

using namespace teamtune;

// An mrb player that also keeps every world situation it decided on.
class Recorder final : public agent::Agent {
 public:
  std::unique_ptr<agent::Agent> clone() const override { return std::make_unique<Recorder>(*this); }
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

std::vector<evaluator::WorldSituation> record(const char* opponent) {
  std::vector<evaluator::WorldSituation> out;
  const simcore::MatchConfig config;
  simcore::Match::AgentList left;
  simcore::Match::AgentList right;
  const agent::TeamSpec mrb = agent::parse_team_spec("mrb");
  const agent::TeamSpec them = agent::parse_team_spec(opponent);
  for (int unum = 1; unum <= config.player.per_team; ++unum) {
    left.push_back(unum != 1 ? std::unique_ptr<agent::Agent>(std::make_unique<Recorder>(out))
                             : agent::make_agent(mrb, unum));
    right.push_back(agent::make_agent(them, unum));
  }
  simcore::Match match(config, 3, std::move(left), std::move(right), "mrb", opponent);
  match.run();
  return out;
}

void BM_Decision(benchmark::State& state, const std::vector<evaluator::WorldSituation>& situations) {
  const evaluator::Weights& weights = evaluator::Weights::defaults();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluator::decide(situations[i], weights));
    i = (i + 1) % situations.size();
  }
  state.counters["situations"] = static_cast<double>(situations.size());
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // recorded before any timing, once per opponent
  static const std::vector<evaluator::WorldSituation> vs_mrb = record("mrb");
  static const std::vector<evaluator::WorldSituation> vs_chaser = record("chaser");
  benchmark::RegisterBenchmark("BM_Decision/vs_mrb", BM_Decision, std::cref(vs_mrb))->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Decision/vs_chaser", BM_Decision, std::cref(vs_chaser))
      ->Unit(benchmark::kMicrosecond);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
