// teamtune screen with the real binary, workers, simulator and SQLite: the stored points
// are the design's (consecutive points differ in one weight), --workers 1 and 2 store the
// same trials, SIGKILL and resuming ends with the uninterrupted screen, --results prints
// the ranking in each format; bad input is one line, exit 2, and creates no file.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "db/reader.h"
#include "tests/app/tuning.h"
#include "tests/db/process.h"
#include "tests/db/sample_records.h"

namespace teamtune::app {
namespace {

using db::testing::Child;
using db::testing::TempDir;
using testing::teamtune;
using namespace testing::tuning;

// ours_attack's 9 free weights (its largest is the row's fixed anchor), 2 trajectories:
// 20 points of 4 matches of 2 x 10 s (2 x 30 s where the effects must move) against simple
std::vector<std::string> screen_arguments(const std::filesystem::path& file, const std::string& workers = "2",
                                          const std::string& half_seconds = "10") {
  return {TEAMTUNE_BINARY, "screen", "--db", file.string(), "--run", "screen", "--situations", "ours_attack",
          "--trajectories", "2", "--matches", "4", "--opponents", "simple", "--half-seconds", half_seconds,
          "--workers", workers};
}
constexpr int kPoints = 20;

int differing_weights(const db::TrialDetail& a, const db::TrialDetail& b) {
  int differ = 0;
  for (std::size_t i = 0; i < a.params.size(); ++i) differ += a.params[i].value != b.params[i].value ? 1 : 0;
  return differ;
}

TEST(ScreenCommand, ItsPointsAreTheDesignsAndAnyWorkersStoreTheSameTrials) {
  const TempDir dir;
  const auto two = teamtune(shell(screen_arguments(dir / "two.db", "2", "30")));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_NE(two.out.find("screen 'screen' started in"), std::string::npos) << two.out;
  EXPECT_NE(two.out.find("2 Morris trajectories over 9 weights, 20 points of 4 matches"), std::string::npos) << two.out;
  EXPECT_NE(two.out.find("rank  situation"), std::string::npos) << "the ranking after the run:\n" << two.out;
  const auto one = teamtune(shell(screen_arguments(dir / "one.db", "1", "30")) + " --quiet");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out, "");
  const std::vector<StoredTrial> trials = stored_trials(dir / "two.db", "screen");
  ASSERT_EQ(trials.size(), static_cast<std::size_t>(kPoints));
  EXPECT_EQ(stored_trials(dir / "one.db", "screen"), trials);

  const db::Reader reader(dir / "two.db");
  const auto run = reader.find_run("screen");
  EXPECT_EQ(run->algorithm, "SCREEN");
  for (int number = 2; number <= kPoints; ++number) {
    if (number == 11) continue;  // the second trajectory's start
    EXPECT_EQ(differing_weights(*reader.trial_by_number(run->id, number - 1), *reader.trial_by_number(run->id, number)), 1)
        << "trial " << number;
  }

  const auto csv = teamtune("screen --db " + (dir / "two.db").string() + " --run screen --results --format csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')), "rank,situation,goal,mu_star,mu_star_se,mu,sigma,effects");
  const auto json = teamtune("screen --db " + (dir / "two.db").string() + " --run screen --results --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json rows = nlohmann::json::parse(json.out);
  ASSERT_EQ(rows.size(), 9u);
  for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_GE(rows[i - 1]["mu_star"], rows[i]["mu_star"]);
  for (const nlohmann::json& row : rows) EXPECT_EQ(row["effects"], 2) << "one effect per weight and trajectory";
  EXPECT_GT(rows[0]["mu_star"].get<double>(), 0) << "some weight moved the objective";
  const auto top = teamtune("screen --db " + (dir / "two.db").string() + " --run screen --results --top 3 --format json");
  EXPECT_EQ(nlohmann::json::parse(top.out).size(), 3u);
}

TEST(ScreenCommand, SigkillAndResumingEndsWithTheUninterruptedScreen) {
  const TempDir dir;
  const auto reference = teamtune(shell(screen_arguments(dir / "reference.db")) + " --quiet");
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  const std::vector<StoredTrial> expected = stored_trials(dir / "reference.db", "screen");
  const std::filesystem::path file = dir / "killed.db";
  db::sample::SplitMix64 random(29);
  int stored = 0;
  int killed_mid_run = 0;
  for (int kill = 0; kill < 3 && stored < kPoints; ++kill) {
    Child screen(screen_arguments(file));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
    while (kill > 0 && trial_count(file, "screen") <= stored) {
      ASSERT_LT(std::chrono::steady_clock::now(), deadline);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(random.below(kill == 0 ? 600 : 300)));
    screen.kill_now();
    const int status = screen.wait();
    std::vector<StoredTrial> now;
    try {
      now = stored_trials(file, "screen");
    } catch (const std::invalid_argument& e) {
      // killed while it created the database (a reader refuses the write it cut off until
      // the next writer rolls it back): nothing can have been stored yet
      ASSERT_EQ(stored, 0) << e.what();
    }
    for (std::size_t n = 0; n < now.size(); ++n) EXPECT_EQ(now[n], expected[n]) << "trial " << n + 1;
    if (WIFSIGNALED(status) && !now.empty() && static_cast<int>(now.size()) < kPoints) ++killed_mid_run;
    stored = static_cast<int>(now.size());
  }
  EXPECT_GE(killed_mid_run, 1);
  const auto last = teamtune(shell(screen_arguments(file)) + " --quiet");
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_EQ(stored_trials(file, "screen"), expected);
}

TEST(ScreenCommand, BadInputIsOneLineExitTwoAndCreatesNoFile) {
  const TempDir dir;
  const std::string db = " --db " + (dir / "bad.db").string() + " --run bad --matches 4 --half-seconds 5";
  const std::vector<std::pair<std::string, std::string>> cases{
      {"--levels 5", "--levels 5: must be even and at least 2"},
      {"--trajectories 1", "--trajectories: 1: must be at least 2"},
      {"--trajectories 5000000", "--trajectories: 5000000: must be at most 1000"},
      {"--situations nowhere", "nowhere"},
      {"--max-matches 100", "--max-matches = 100: the screen's 10 trajectories x 100 points x 4 matches need 4000"},
      {"--lower 2 --upper 1", "--lower"},
      {"--results", "bad.db: no such database file"},
  };
  for (const auto& [arguments, message] : cases) {
    const auto bad = teamtune("screen" + db + " " + arguments);
    EXPECT_EQ(bad.exit_code, 2) << arguments << "\n" << bad.err;
    EXPECT_EQ(bad.err_lines(), 1) << arguments << "\n" << bad.err;
    EXPECT_NE(bad.err.find(message), std::string::npos) << arguments << "\n" << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "bad.db")) << arguments;
  }
  // --results of a run that is not a screen
  const auto sweep = teamtune("sweep --db " + (dir / "sweep.db").string() +
                              " --run s --weight ours_attack.shot_chance=0:1:2 --matches 2 --half-seconds 2 --quiet");
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  const auto not_screen = teamtune("screen --db " + (dir / "sweep.db").string() + " --run s --results");
  EXPECT_EQ(not_screen.exit_code, 2);
  EXPECT_NE(not_screen.err.find("run 's' is not a screen (its algorithm is SWEEP)"), std::string::npos) << not_screen.err;
}

}  // namespace
}  // namespace teamtune::app
