// Crash safety (issue 5 "Must show"): the writer process killed with SIGKILL at 20
// random moments (from open and migration to mid-commit). After each kill the database
// passes PRAGMA integrity_check, every committed trial is there and complete, and the
// next writer resumes the run where it stopped.
#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <thread>

#include "db/reader.h"
#include "db/writer.h"
#include "tests/db/process.h"
#include "tests/db/sample_records.h"
#include "tests/db/temp_dir.h"

namespace teamtune::db {
namespace {

using testing::Child;
using testing::TempDir;

constexpr int kMatches = 16;

// The highest N of the "committed N" lines, 0 if none.
int last_committed(const std::string& output) {
  std::istringstream lines(output);
  int last = 0;
  std::string word;
  for (int number = 0; lines >> word >> number;) last = number;
  return last;
}

TEST(CrashTest, SigkillAtTwentyRandomMomentsLosesNoCommittedTrial) {
  const TempDir dir;
  const auto file = dir / "crash.db";
  sample::SplitMix64 random(20261214);  // fixed: the same moments every run
  int stored = 0;
  int kills_after_commits = 0;
  for (int kill = 0; kill < 20; ++kill) {
    // the first moments fall into process start, open and schema creation
    const int delay_us = kill < 3 ? random.below(15000) : random.below(250000);
    Child writer({TEAMTUNE_DB_HELPER, "write", file.string(), "crash", "1000000", std::to_string(kMatches)});
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
    writer.kill_now();
    const int status = writer.wait();
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "kill " << kill << ": status " << status;
    const int reported = last_committed(writer.output());
    SCOPED_TRACE("kill " + std::to_string(kill) + " after " + std::to_string(delay_us) + " us, reported " +
                 std::to_string(reported));
    if (reported > 0) ++kills_after_commits;

    if (stored == 0 && reported == 0) {
      // killed before the first commit: there may be no database, a blank one, an empty
      // run, or a first write cut off, which the next writer (the next kill's) rolls back
      std::error_code ignored;
      if (!std::filesystem::exists(file, ignored)) continue;
      try {
        const Reader reader(file);
        EXPECT_TRUE(reader.check().ok());
      } catch (const std::invalid_argument& error) {
        const std::string what = error.what();
        EXPECT_TRUE(what.find("empty") != std::string::npos || what.find("a write that was cut off") != std::string::npos)
            << what;
      }
      continue;
    }
    const Reader reader(file);
    const CheckReport report = reader.check();
    EXPECT_TRUE(report.integrity_errors.empty()) << report.integrity_errors.front();
    EXPECT_EQ(report.foreign_key_violations, 0);
    EXPECT_TRUE(report.incomplete_trials.empty());
    const auto run = reader.find_run("crash");
    ASSERT_TRUE(run);
    const auto trials = reader.trials(run->id, TrialOrder::kNumber);
    const int count = static_cast<int>(trials.size());
    // everything reported committed is there; at most the one committed after the last line
    EXPECT_GE(count, stored);
    EXPECT_GE(count, reported);
    EXPECT_LE(count, std::max(reported, stored) + 1);
    for (int number = stored + 1; number <= count; ++number) {
      const auto trial = reader.trial_by_number(run->id, number);
      ASSERT_TRUE(trial);
      const TrialRecord expected = sample::trial(number, kMatches);
      ASSERT_EQ(trial->matches.size(), expected.matches.size()) << "trial " << number;
      EXPECT_EQ(trial->matches.back().state_hash, expected.matches.back().state_hash);
      EXPECT_EQ(trial->summary.objective, expected.objective);
      EXPECT_EQ(trial->params.size(), expected.params.size());
    }
    stored = count;
  }
  std::cout << "trials stored over 20 kills: " << stored << ", kills after a commit: " << kills_after_commits << '\n';
  EXPECT_GE(kills_after_commits, 10);

  // and the run goes on where it stopped
  Child finisher({TEAMTUNE_DB_HELPER, "write", file.string(), "crash", std::to_string(stored + 5),
                  std::to_string(kMatches)});
  finisher.output();
  const int status = finisher.wait();
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const Reader reader(file);
  EXPECT_TRUE(reader.check().ok());
  EXPECT_EQ(static_cast<int>(reader.trials(reader.find_run("crash")->id).size()), stored + 5);
  const auto events = reader.events(reader.find_run("crash")->id);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().kind, "resumed");
}

}  // namespace
}  // namespace teamtune::db
