// Small tuning runs of the real binary for the command-line tests: the arguments, the
// uninterrupted reference run, and what a run stored, read back for comparison.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "db/reader.h"
#include "tests/app/cli.h"
#include "tests/db/temp_dir.h"

namespace teamtune::app::testing::tuning {

using db::testing::TempDir;

constexpr int kTrials = 10;

// A small run: 10 trials of 4 matches (one seed, mrb and chaser, both sides), halves of
// 5 s, validations of 4 held-out matches.
inline std::vector<std::string> tune_arguments(const std::filesystem::path& file, const std::string& workers = "2",
                                               const std::string& half_seconds = "5") {
  return {TEAMTUNE_BINARY, "tune", "--db", file.string(), "--run", "small", "--matches", "4", "--max-evals",
          std::to_string(kTrials), "--half-seconds", half_seconds, "--validation-matches", "4", "--workers", workers,
          "--seed", "7"};
}

inline std::string shell(const std::vector<std::string>& arguments) {
  std::string text;
  for (std::size_t i = 1; i < arguments.size(); ++i) text += (i > 1 ? " " : "") + arguments[i];
  return text;
}

// Everything about a run's trials that must not depend on how the run was made.
struct StoredTrial {
  int number = 0;
  std::uint64_t params_hash = 0;
  std::optional<double> objective;
  std::optional<double> standard_error;
  db::TrialStatus status = db::TrialStatus::kOk;
  std::vector<std::tuple<std::uint64_t, std::string, db::Side, int, int, std::uint64_t>> matches;
  bool operator==(const StoredTrial&) const = default;
};

// None while there is no database yet.
inline std::vector<StoredTrial> stored_trials(const std::filesystem::path& file, const std::string& run = "small") {
  std::vector<StoredTrial> trials;
  if (!std::filesystem::exists(file)) return trials;
  const db::Reader reader(file);
  const auto summary = reader.find_run(run);
  if (!summary) return trials;
  for (const db::TrialSummary& t : reader.trials(summary->id, db::TrialOrder::kNumber)) {
    StoredTrial trial{t.number, t.params_hash, t.objective, t.standard_error, t.status, {}};
    const std::optional<db::TrialDetail> detail = reader.trial(t.id);
    for (const db::MatchRow& m : detail->matches) {
      trial.matches.emplace_back(m.seed, m.opponent, m.side, m.goals_for, m.goals_against, m.state_hash);
    }
    trials.push_back(std::move(trial));
  }
  return trials;
}

// (label, objective, match hashes) of every validation.
inline std::vector<std::tuple<std::string, double, std::vector<std::uint64_t>>> stored_validations(
    const std::filesystem::path& file) {
  const db::Reader reader(file);
  std::vector<std::tuple<std::string, double, std::vector<std::uint64_t>>> result;
  for (const db::StoredValidation& v : reader.validations(reader.find_run("small")->id)) {
    std::vector<std::uint64_t> hashes;
    for (const db::MatchRow& m : v.matches) hashes.push_back(m.state_hash);
    result.emplace_back(v.label, v.objective, hashes);
  }
  return result;
}

inline std::vector<std::string> event_kinds(const std::filesystem::path& file) {
  const db::Reader reader(file);
  std::vector<std::string> kinds;
  for (const db::StoredEvent& e : reader.events(reader.find_run("small")->id)) kinds.push_back(e.kind);
  return kinds;
}

// Trials stored so far, 0 while the database is not there yet.
inline int trial_count(const std::filesystem::path& file) {
  try {
    const db::Reader reader(file);
    const auto run = reader.find_run("small");
    return run ? run->trial_count : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

inline void wait_for_trials(const std::filesystem::path& file, int count) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (trial_count(file) < count) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "no trial " << count << " in " << file;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

inline int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

// The uninterrupted run everything else is compared with.
inline std::filesystem::path reference_run(const TempDir& dir, const std::string& half_seconds = "5") {
  const std::filesystem::path file = dir / "reference.db";
  const auto run = teamtune(shell(tune_arguments(file, "2", half_seconds)) + " --quiet");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(stored_trials(file).size(), static_cast<std::size_t>(kTrials));
  return file;
}

}  // namespace teamtune::app::testing::tuning
