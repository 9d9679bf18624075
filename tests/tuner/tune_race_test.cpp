// The coordinator with racing and CMA-ES on the search benchmark's executor (a noisy
// function in place of matches, tuner/function_executor.h) and real SQLite files: the
// race stores its blocks and decisions, chooses the best by the final race, keeps the
// budget, and a run stopped at any moment and resumed ends exactly as an uninterrupted one.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "agent/team.h"
#include "db/reader.h"
#include "tests/db/temp_dir.h"
#include "tuner/function_executor.h"
#include "process/progress.h"
#include "tuner/tuner.h"

namespace teamtune::tuner {
namespace {

using db::testing::TempDir;

RunConfig race_config(const std::string& algorithm = "CMAES") {
  RunConfig config;
  config.algorithm = algorithm;
  config.seed = 3;
  if (algorithm == "CMAES") config.population = 6;
  config.situations = parse_situations({"ours_attack"}, "--situations");
  config.objective = Objective::parse("xg", "--objective");
  config.matches = 8;
  config.opponents = {agent::parse_team_spec("chaser")};
  config.validation_matches = 0;
  config.race = RaceRules{.level = 0.1, .max_blocks = 4, .final_candidates = 4, .final_blocks = 3, .first_seed = 2000001};
  config.stopping.max_evals = 25;
  return config;
}

NoisyFunction bowl(const ParameterSpace& space) {
  NoisyFunction f;
  f.optimum = space.start_point();
  for (double& x : f.optimum) x = 0.5 * x + 0.2;
  f.scale = 2;
  f.noise = 0.8;
  f.seed_share = 0.5;
  return f;
}

// Stops (as a first SIGINT would) once the executor has played `after` matches.
class StopAfter final : public process::StopRequests {
 public:
  StopAfter(const FunctionExecutor& executor, long after) : executor_(executor), after_(after) {}
  int count() const override { return executor_.matches_played() >= after_ ? 1 : 0; }
  int signal() const override { return 2; }

 private:
  const FunctionExecutor& executor_;
  long after_;
};

struct Stored {
  std::vector<std::tuple<int, std::uint64_t, std::optional<double>>> trials;
  std::vector<std::tuple<std::int64_t, std::string, int, double, int>> blocks;  // trial, kind, block, objective, matches
  std::vector<std::string> decisions;
  std::optional<std::int64_t> chosen;
  bool operator==(const Stored&) const = default;
};

Stored stored(const std::filesystem::path& file) {
  const db::Reader reader(file);
  const auto run = reader.find_run("race");
  Stored s;
  for (const db::TrialSummary& t : reader.trials(run->id, db::TrialOrder::kNumber)) {
    s.trials.emplace_back(t.number, t.params_hash, t.objective);
    for (const db::StoredBlock& b : reader.blocks(t.id)) {
      s.blocks.emplace_back(t.id, std::string(db::to_string(b.kind)), b.block, b.objective, b.match_count);
    }
  }
  for (const db::StoredEvent& e : reader.events(run->id)) {
    if (e.kind.rfind("race_", 0) == 0) s.decisions.push_back(e.kind + " " + e.detail_json);
  }
  if (run->chosen) s.chosen = run->best_trial_id;
  return s;
}

TuneOutcome run(const std::filesystem::path& file, const RunConfig& config, const process::StopRequests* stops = nullptr,
                long* played = nullptr) {
  TuneRequest request{file, "race", config};
  const ParameterSpace space = config.space();
  FunctionExecutor executor(space, bowl(space));
  std::ostringstream quiet;
  process::Progress progress(process::ProgressMode::kQuiet, quiet);
  std::optional<StopAfter> stop_after;
  if (played != nullptr && *played >= 0) stop_after.emplace(executor, *played);
  const TuneOutcome outcome = tune(request, executor, progress, stop_after ? &*stop_after : stops);
  if (played != nullptr) *played = executor.matches_played();
  return outcome;
}

TEST(TuneRace, TheRaceStoresBlocksAndDecisionsAndChoosesTheBestByTheFinalRace) {
  const TempDir dir;
  long played = -1;
  const TuneOutcome outcome = run(dir / "race.db", race_config(), nullptr, &played);
  EXPECT_EQ(outcome.end, TuneEnd::kFinished);
  EXPECT_EQ(outcome.trials, 25);
  const Stored s = stored(dir / "race.db");
  ASSERT_TRUE(s.chosen.has_value());
  EXPECT_EQ(outcome.best_trial_id, s.chosen);
  int training = 0, finals = 0;
  for (const auto& [trial, kind, block, objective, matches] : s.blocks) {
    EXPECT_EQ(matches, 8);
    (kind == "final" ? finals : training) += 1;
  }
  // every trial's own block, further training blocks, and final blocks
  EXPECT_GT(training, 25);
  EXPECT_GT(finals, 0);
  // every match the executor played is stored in a block
  EXPECT_EQ(played, 8L * static_cast<long>(s.blocks.size()));
  EXPECT_EQ(s.decisions.back().rfind("race_final_winner", 0), 0u) << s.decisions.back();
  EXPECT_TRUE(db::Reader(dir / "race.db").check().ok());
}

TEST(TuneRace, StoppedAtAnyMomentAndResumedItEndsAsAnUninterruptedRun) {
  const TempDir dir;
  long total = -1;
  run(dir / "reference.db", race_config(), nullptr, &total);
  const Stored reference = stored(dir / "reference.db");
  // stops inside trials, race blocks and the final race; each resumed to the end
  for (const long after : {1L, 9L, 40L, 97L, total / 2, total - 20, total - 1}) {
    SCOPED_TRACE("stopped after " + std::to_string(after) + " of " + std::to_string(total) + " matches");
    const std::filesystem::path file = dir / ("stopped-" + std::to_string(after) + ".db");
    long played = after;
    const TuneOutcome first = run(file, race_config(), nullptr, &played);
    EXPECT_EQ(first.end, TuneEnd::kInterrupted);
    const TuneOutcome resumed = run(file, race_config());
    EXPECT_EQ(resumed.end, TuneEnd::kFinished);
    EXPECT_EQ(stored(file), reference);
  }
}

TEST(TuneRace, TheMatchBudgetCountsRaceBlocksAndKeepsTheFinalRaceAside) {
  const TempDir dir;
  RunConfig config = race_config();
  config.stopping.max_evals.reset();
  config.stopping.max_matches = 600;
  long played = -1;
  const TuneOutcome outcome = run(dir / "budget.db", config, nullptr, &played);
  EXPECT_EQ(outcome.end, TuneEnd::kFinished);
  EXPECT_EQ(outcome.stop_reason, "max_matches");
  EXPECT_LE(played, 600);
  // the final race had its reserve: it played
  const Stored s = stored(dir / "budget.db");
  EXPECT_TRUE(s.chosen.has_value());
}

TEST(TuneRace, NloptWithRaceToo) {
  const TempDir dir;
  const RunConfig config = race_config("LN_COBYLA");
  run(dir / "a.db", config);
  long played = 50;
  run(dir / "b.db", config, nullptr, &played);
  run(dir / "b.db", config);
  EXPECT_EQ(stored(dir / "b.db"), stored(dir / "a.db"));
  EXPECT_TRUE(stored(dir / "a.db").chosen.has_value());
}

}  // namespace
}  // namespace teamtune::tuner
