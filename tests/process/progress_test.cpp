// What a tuning run shows: on a terminal one status line rewritten in place, otherwise
// one log line per trial, nothing with --quiet.
#include "process/progress.h"

#include <gtest/gtest.h>

#include <sstream>

namespace teamtune::tuner {
namespace {

process::TrialProgress sample_trial() {
  process::TrialProgress trial;
  trial.number = 7;
  trial.budget = 60;
  trial.objective = 0.1875;
  trial.standard_error = 0.03125;
  trial.best = 0.25;
  trial.best_number = 3;
  trial.matches = 16;
  trial.wall_seconds = 12.5;
  trial.matches_per_second = 1.28;
  trial.eta_seconds = 5400;
  return trial;
}

TEST(Progress, ATerminalGetsOneStatusLineRewrittenInPlace) {
  std::ostringstream out;
  process::Progress progress(process::ProgressMode::kTerminal, out);
  progress.trial(sample_trial());
  EXPECT_EQ(out.str(),
            "\r\033[Ktrial 7/60  best 0.2500 (trial 3)  last 0.1875 ± 0.0312  1.28 matches/s  ETA 1h30m");
  // news goes above the status line, which is then drawn again
  progress.message("validating 'best'");
  const std::string status = "trial 7/60  best 0.2500 (trial 3)  last 0.1875 ± 0.0312  1.28 matches/s  ETA 1h30m";
  EXPECT_EQ(out.str(), "\r\033[K" + status + "\r\033[Kvalidating 'best'\n\r\033[K" + status);
  progress.finish();
  EXPECT_EQ(out.str().back(), '\n');
}

TEST(Progress, OtherwiseOneLinePerTrial) {
  std::ostringstream out;
  process::Progress progress(process::ProgressMode::kLines, out);
  progress.trial(sample_trial());
  process::TrialProgress failed = sample_trial();
  failed.number = 8;
  failed.objective.reset();
  failed.failure = "trial 8 match 2: worker 1 (pid 9) was killed by signal 9 (Killed) while playing it";
  failed.eta_seconds.reset();
  progress.trial(failed);
  EXPECT_EQ(out.str(),
            "trial 7/60: objective 0.1875 ± 0.0312 (16 matches, 12.5 s); best 0.2500 (trial 3); 1.28 matches/s; "
            "ETA 1h30m\n"
            "trial 8/60: failed after 12.5 s, no match stored [trial 8 match 2: worker 1 (pid 9) was killed by signal "
            "9 (Killed) while playing it]; best 0.2500 (trial 3); 1.28 matches/s; ETA -\n");
}

TEST(Progress, QuietPrintsNothing) {
  std::ostringstream out;
  {
    process::Progress progress(process::ProgressMode::kQuiet, out);
    progress.message("run started");
    progress.trial(sample_trial());
    progress.replayed(3, 3);
  }
  EXPECT_TRUE(out.str().empty());
}

}  // namespace
}  // namespace teamtune::tuner
