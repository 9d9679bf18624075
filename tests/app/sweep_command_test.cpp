// teamtune sweep with the real binary, real workers, the real simulator (short matches)
// and real SQLite files: a grid's points are trials of the same matches around the
// weights file, in row-major order; --workers 1 and 2 store the same trials; SIGKILL at
// random moments and resuming ends with the uninterrupted sweep; the report draws it;
// bad input is one line, exit 2, and creates no file.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "db/reader.h"
#include "evaluator/weights.h"
#include "tests/app/tuning.h"
#include "tests/db/process.h"
#include "tests/db/sample_records.h"

namespace teamtune::app {
namespace {

using db::testing::Child;
using db::testing::TempDir;
using testing::read_file;
using testing::teamtune;
using namespace testing::tuning;

// 3 x 2 points of 4 matches (one seed, chaser and simple, both sides), halves of 5 s
std::vector<std::string> sweep_arguments(const std::filesystem::path& file, const std::string& workers = "2") {
  return {TEAMTUNE_BINARY, "sweep", "--db", file.string(), "--run", "grid",
          "--weight", "ours_attack.shot_chance=0:3:3", "--weight", "ours_midfield.possession=0.5:1.5:2",
          "--matches", "4", "--opponents", "chaser,simple", "--half-seconds", "5", "--workers", workers};
}

constexpr int kPoints = 6;

double param(const db::TrialDetail& trial, const std::string& situation, const std::string& goal) {
  for (const db::TrialParam& p : trial.params) {
    if (p.situation == situation && p.goal == goal) return p.value;
  }
  ADD_FAILURE() << "no " << situation << "." << goal;
  return -1;
}

TEST(SweepCommand, AGridsPointsAreTrialsOfTheSameMatchesAroundTheWeightsFile) {
  const TempDir dir;
  const auto two = teamtune(shell(sweep_arguments(dir / "two.db")));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.out.find("sweep 'grid' started in"), std::string::npos) << two.out;
  EXPECT_NE(two.out.find("ours_attack.shot_chance (3 values) x ours_midfield.possession (2 values), 6 points"),
            std::string::npos)
      << two.out;
  const auto one = teamtune(shell(sweep_arguments(dir / "one.db", "1")) + " --quiet");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const std::vector<StoredTrial> trials = stored_trials(dir / "two.db", "grid");
  ASSERT_EQ(trials.size(), static_cast<std::size_t>(kPoints));
  EXPECT_EQ(stored_trials(dir / "one.db", "grid"), trials);

  const db::Reader reader(dir / "two.db");
  const auto run = reader.find_run("grid");
  EXPECT_EQ(run->algorithm, "SWEEP");
  EXPECT_EQ(run->status, db::RunStatus::kFinished);
  const evaluator::Weights& defaults = evaluator::Weights::defaults();
  const double attack[] = {0, 1.5, 3};
  const double midfield[] = {0.5, 1.5};
  for (int number = 1; number <= kPoints; ++number) {
    const auto trial = reader.trial_by_number(run->id, number);
    ASSERT_TRUE(trial);
    // row-major: the second weight varies fastest
    EXPECT_EQ(param(*trial, "ours_attack", "shot_chance"), attack[(number - 1) / 2]) << number;
    EXPECT_EQ(param(*trial, "ours_midfield", "possession"), midfield[(number - 1) % 2]) << number;
    int others = 0;
    for (const db::TrialParam& p : trial->params) {
      if ((p.situation == "ours_attack" && p.goal == "shot_chance") ||
          (p.situation == "ours_midfield" && p.goal == "possession")) {
        continue;
      }
      const auto s = evaluator::situation_from_name(p.situation);
      const auto g = evaluator::goal_from_name(p.goal);
      EXPECT_EQ(p.value, defaults.get(*s, *g)) << p.situation << "." << p.goal;
      ++others;
    }
    EXPECT_EQ(others, evaluator::kSituationCount * evaluator::kGoalCount - 2);
    // every point on the same matches: seeds, opponents and sides as the first point's
    for (std::size_t m = 0; m < trials[static_cast<std::size_t>(number - 1)].matches.size(); ++m) {
      const auto& mine = trials[static_cast<std::size_t>(number - 1)].matches[m];
      const auto& first = trials[0].matches[m];
      EXPECT_EQ(std::get<0>(mine), std::get<0>(first));
      EXPECT_EQ(std::get<1>(mine), std::get<1>(first));
      EXPECT_EQ(std::get<2>(mine), std::get<2>(first));
    }
  }

  // the same command again: nothing to do; other settings under the name: refused
  const auto again = teamtune(shell(sweep_arguments(dir / "two.db")));
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("was already finished"), std::string::npos) << again.out;
  std::vector<std::string> other = sweep_arguments(dir / "two.db");
  other[7] = "ours_attack.shot_chance=0:3:4";
  const auto refused = teamtune(shell(other));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.err_lines(), 1) << refused.err;
  EXPECT_NE(refused.err.find("was started with other settings (sweep"), std::string::npos) << refused.err;
  EXPECT_EQ(stored_trials(dir / "two.db", "grid"), trials);

  // --results: per point the objective (the trial's), the paired difference to the reference
  const auto results = teamtune("sweep --db " + (dir / "two.db").string() + " --run grid --results --format json");
  ASSERT_EQ(results.exit_code, 0) << results.err;
  const nlohmann::json rows = nlohmann::json::parse(results.out);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kPoints));
  for (const nlohmann::json& row : rows) {
    const int number = row["trial"].get<int>();
    EXPECT_EQ(row["objective"].get<double>(), *reader.trial_by_number(run->id, number)->summary.objective);
    EXPECT_EQ(row["ours_attack.shot_chance"].get<double>(), attack[(number - 1) / 2]);
    if (number == 5) {
      EXPECT_EQ(row["objective_difference"].get<double>(), 0.0);
    }
    EXPECT_TRUE(row.contains("possession_difference_high"));
  }
  const auto table = teamtune("sweep --db " + (dir / "two.db").string() + " --run grid --results");
  EXPECT_NE(table.out.find("differences to trial 5 (the point nearest the start weights)"), std::string::npos) << table.out;

  // the report's sweep: every point, the reference (nearest the start weights
  // shot_chance 2.5, possession 0.6: trial 5 at 3 and 0.5) at difference 0
  if (!TEAMTUNE_WITH_REPORTS) return;
  const auto report = teamtune("report --db " + (dir / "two.db").string() + " -o " + (dir / "r.html").string());
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string html = read_file((dir / "r.html").string());
  EXPECT_NE(html.find("id=\"run-1-sweep\""), std::string::npos);
  const std::string open = "<script type=\"application/json\" id=\"report-data\">";
  const std::size_t at = html.find(open);
  ASSERT_NE(at, std::string::npos);
  const std::size_t from = at + open.size();
  const nlohmann::json data = nlohmann::json::parse(html.substr(from, html.find("</script>", from) - from));
  const nlohmann::json& sweep = data["runs"][0]["sweep"];
  ASSERT_EQ(sweep["points"].size(), static_cast<std::size_t>(kPoints));
  EXPECT_EQ(sweep["reference"], 5);
  EXPECT_EQ(sweep["axes"][0]["start"], defaults.get(evaluator::TacticalSituation::kOursAttack, evaluator::GoalId::kShotChance));
  for (const nlohmann::json& point : sweep["points"]) {
    EXPECT_EQ(point["measures"]["objective"]["mean"].get<double>(),
              *reader.trial_by_number(run->id, point["number"].get<int>())->summary.objective)
        << "the objective's mean is the trial's";
    if (point["number"] == 5) {
      EXPECT_EQ(point["differences"]["objective"]["mean"].get<double>(), 0.0);
    }
  }
}

TEST(SweepCommand, SigkillAtRandomMomentsAndResumingEndsWithTheUninterruptedSweep) {
  const TempDir dir;
  const auto reference = teamtune(shell(sweep_arguments(dir / "reference.db")) + " --quiet");
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const std::vector<StoredTrial> expected = stored_trials(dir / "reference.db", "grid");
  const std::filesystem::path file = dir / "killed.db";
  db::sample::SplitMix64 random(23);
  int stored = 0;
  int killed_mid_run = 0;
  const auto count = [&] { return static_cast<int>(stored_trials(file, "grid").size()); };
  for (int kill = 0; kill < 4 && stored < kPoints; ++kill) {
    Child sweep(sweep_arguments(file));
    // after the resumed sweep has stored a trial of its own
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (kill > 0 && count() <= stored) {
      ASSERT_LT(std::chrono::steady_clock::now(), deadline);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(random.below(kill == 0 ? 300 : 150)));
    sweep.kill_now();
    const int status = sweep.wait();
    const std::vector<StoredTrial> now = stored_trials(file, "grid");
    ASSERT_GE(now.size(), static_cast<std::size_t>(stored));
    for (std::size_t n = 0; n < now.size(); ++n) EXPECT_EQ(now[n], expected[n]) << "trial " << n + 1;
    if (WIFSIGNALED(status) && static_cast<int>(now.size()) < kPoints && !now.empty()) ++killed_mid_run;
    stored = static_cast<int>(now.size());
  }
  EXPECT_GE(killed_mid_run, 2);
  const auto last = teamtune(shell(sweep_arguments(file)));
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_EQ(stored_trials(file, "grid"), expected);
}

TEST(SweepCommand, BadInputIsOneLineExitTwoAndCreatesNoFile) {
  const TempDir dir;
  const std::string db = " --db " + (dir / "bad.db").string() + " --run bad --matches 4 --half-seconds 5";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--weight ours_attack.nothing=0:1:3", "--weight = 'ours_attack.nothing': not a weight (SITUATION.GOAL; situations: "},
      {"--weight attack.shot_chance=0:1:3", "not a weight"},
      {"--weight ours_attack.shot_chance", "must be SITUATION.GOAL=FROM:TO:N"},
      {"--weight ours_attack.shot_chance=0:1", "the range must be FROM:TO:N"},
      {"--weight ours_attack.shot_chance=2:1:5", "the range is empty (FROM must be below TO)"},
      {"--weight ours_attack.shot_chance=1:1:5", "the range is empty"},
      {"--weight ours_attack.shot_chance=0:1:1", "N must be at least 2 values"},
      {"--weight ours_attack.shot_chance=0:1:2000000000", "N must be at most 1000 values"},
      // read as 32 bits, 4294967299 was a 3-point sweep and 2147483648 "at least 2"
      {"--weight ours_attack.shot_chance=0:1:4294967299", "N must be at most 1000 values"},
      {"--weight ours_attack.shot_chance=0:1:2147483648", "N must be at most 1000 values"},
      {"--weight ours_attack.shot_chance=0:1:99999999999999999999999", "N must be at most 1000 values"},
      {"--weight ours_attack.shot_chance=0:1:-3", "the range must be FROM:TO:N"},
      {"--weight ours_attack.shot_chance=-1:1:3", "FROM and TO must be finite weights >= 0"},
      {"--weight ours_attack.shot_chance=0:1:3 --weight ours_attack.shot_chance=0:2:3", "is given twice"},
      {"--weight ours_attack.shot_chance=0:1:3 --weight ours_defence.possession=0:1:3 --weight loose_attack.possession=0:1:3",
       "give one weight (a curve) or two (a grid), not 3"},
      {"--weight ours_attack.shot_chance=0:1:10 --weight ours_defence.possession=0:1:10 --max-matches 399",
       "--max-matches = 399: 100 points x 4 matches need 400 matches: fewer points"},
      {"--weight ours_attack.shot_chance=0:1:3 --weights missing.json", "missing.json"},
      {"", "--weight: give one weight (a curve) or two (a grid), not 0"},
      {"--results", "bad.db: no such database file"},
  };
  for (const auto& [arguments, message] : cases) {
    const auto bad = teamtune("sweep" + db + " " + arguments);
    EXPECT_EQ(bad.exit_code, 2) << arguments << "\n" << bad.err;
    EXPECT_EQ(bad.err_lines(), 1) << arguments << "\n" << bad.err;
    EXPECT_NE(bad.err.find(message), std::string::npos) << arguments << "\n" << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.db")) << arguments;
  }
}

}  // namespace
}  // namespace teamtune::app
