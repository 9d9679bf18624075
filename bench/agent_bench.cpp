// One agent cycle (world-model update + decision + skill), on percepts recorded from a
// real match so that the cycle sees what it sees in play.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "agent/player_agent.h"
#include "agent/teams/simple.h"
#include "agent/team.h"
#include "simcore/match.h"

namespace {

using namespace teamtune;

class Recorder final : public agent::Agent {
 public:
  std::unique_ptr<agent::Agent> clone() const override { return std::make_unique<Recorder>(*this); }
  explicit Recorder(std::vector<agent::Percept>& out) : out_(out) {}
  agent::Commands think(const agent::Percept& p) override {
    out_.push_back(p);
    return inner_.think(p);
  }

 private:
  std::vector<agent::Percept>& out_;
  agent::PlayerAgent inner_{std::make_unique<agent::SimpleDecider>()};
};

// the percepts of left player 7 over two minutes of simple against chaser
const std::vector<agent::Percept>& recorded() {
  static const std::vector<agent::Percept> percepts = [] {
    std::vector<agent::Percept> out;
    simcore::MatchConfig config;
    config.referee.half_seconds = 60;
    simcore::Match::AgentList left;
    for (int unum = 1; unum <= config.player.per_team; ++unum) {
      if (unum == 7) {
        left.push_back(std::make_unique<Recorder>(out));
      } else {
        left.push_back(agent::make_agent(agent::parse_team_spec("simple"), unum));
      }
    }
    simcore::Match::AgentList right;
    for (int unum = 1; unum <= config.player.per_team; ++unum) {
      right.push_back(agent::make_agent(agent::parse_team_spec("chaser"), unum));
    }
    simcore::Match match(config, 3, std::move(left), std::move(right), "simple", "chaser");
    match.run();
    return out;
  }();
  return percepts;
}

void BM_AgentCycle(benchmark::State& state) {
  const std::vector<agent::Percept>& percepts = recorded();
  for (auto _ : state) {
    state.PauseTiming();
    auto agent = std::make_unique<agent::PlayerAgent>(std::make_unique<agent::SimpleDecider>());
    state.ResumeTiming();
    for (const agent::Percept& p : percepts) benchmark::DoNotOptimize(agent->think(p));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(percepts.size()));
  // seconds per cycle (printed with an SI prefix: 3.2u = 3.2 microseconds)
  state.counters["per_cycle"] = benchmark::Counter(
      static_cast<double>(state.iterations() * static_cast<std::int64_t>(percepts.size())),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_AgentCycle)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
