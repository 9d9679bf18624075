// Small tuning runs of the real binary for the command-line tests: the arguments, the
// uninterrupted reference run, and what a run stored, read back for comparison.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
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
// 5 s, validations of 4 held-out matches; NLopt's default search unless `search` says
// otherwise (e.g. kCmaesWithRace).
inline std::vector<std::string> tune_arguments(const std::filesystem::path& file, const std::string& workers = "2",
                                               const std::string& half_seconds = "5",
                                               const std::vector<std::string>& search = {}) {
  std::vector<std::string> arguments{TEAMTUNE_BINARY, "tune", "--db", file.string(), "--run", "small", "--matches", "4",
                                     "--max-evals", std::to_string(kTrials), "--half-seconds", half_seconds,
                                     "--validation-matches", "4", "--workers", workers, "--seed", "7"};
  arguments.insert(arguments.end(), search.begin(), search.end());
  return arguments;
}

// CMA-ES in generations of 5 (trials 2-6, 7-10 after the start), racing with short races:
// every trial challenges, the incumbent plays up to 3 blocks, 3 candidates meet in a final
// race of up to 2 fresh blocks.
inline const std::vector<std::string> kCmaesWithRace{"--algorithm", "CMAES", "--population", "5", "--race", "0.05",
                                                     "--race-max-blocks", "3", "--final-candidates", "3",
                                                     "--final-blocks", "2"};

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
  // every further block the race stored: (kind, block, objective, the matches' state hashes)
  std::vector<std::tuple<std::string, int, double, std::vector<std::uint64_t>>> blocks;
  bool operator==(const StoredTrial&) const = default;
};

// A database a command is creating: none yet while the file does not exist, or while it is
// still blank (a command killed before its first transaction leaves it so, and the next
// one creates the schema in it).
inline std::optional<db::Reader> created_database(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) return std::nullopt;
  try {
    return std::optional<db::Reader>(std::in_place, file);
  } catch (const std::exception& e) {
    const std::string message = e.what();
    // db/connection.cpp's words for a blank file and for a blank SQLite database
    if (message.find("an empty file") != std::string::npos ||
        message.find("not yet a teamtune database") != std::string::npos) {
      return std::nullopt;
    }
    throw;
  }
}

// None while there is no database yet.
inline std::vector<StoredTrial> stored_trials(const std::filesystem::path& file, const std::string& run = "small") {
  std::vector<StoredTrial> trials;
  const std::optional<db::Reader> database = created_database(file);
  if (!database) return trials;
  const db::Reader& reader = *database;
  const auto summary = reader.find_run(run);
  if (!summary) return trials;
  for (const db::TrialSummary& t : reader.trials(summary->id, db::TrialOrder::kNumber)) {
    StoredTrial trial{t.number, t.params_hash, t.objective, t.standard_error, t.status, {}, {}};
    const std::optional<db::TrialDetail> detail = reader.trial(t.id);
    for (const db::MatchRow& m : detail->matches) {
      trial.matches.emplace_back(m.seed, m.opponent, m.side, m.goals_for, m.goals_against, m.state_hash);
    }
    for (const db::StoredBlock& b : reader.blocks(t.id, true)) {
      if (b.kind == db::BlockKind::kTraining && b.block == 0) continue;  // the matches above
      std::vector<std::uint64_t> hashes;
      for (const db::MatchRow& m : b.matches) hashes.push_back(m.state_hash);
      trial.blocks.emplace_back(std::string(db::to_string(b.kind)), b.block, b.objective, hashes);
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

// The race's decisions as stored (kind and detail), and the run's chosen trial.
inline std::pair<std::vector<std::string>, std::optional<std::int64_t>> race_outcome(const std::filesystem::path& file) {
  const db::Reader reader(file);
  const auto run = reader.find_run("small");
  std::vector<std::string> decisions;
  for (const db::StoredEvent& e : reader.events(run->id)) {
    if (e.kind.rfind("race_", 0) == 0) decisions.push_back(e.kind + " " + e.detail_json);
  }
  return {decisions, run->chosen ? run->best_trial_id : std::nullopt};
}

// The detail of the run's last event, which for a run stopped by a signal must be
// `interrupted`, the run marked so.
inline nlohmann::json interruption(const std::filesystem::path& file) {
  const db::Reader reader(file);
  const auto run = reader.find_run("small");
  EXPECT_EQ(run->status, db::RunStatus::kInterrupted);
  const db::StoredEvent event = reader.events(run->id).back();
  EXPECT_EQ(event.kind, "interrupted");
  return nlohmann::json::parse(event.detail_json);
}

inline std::vector<std::string> event_kinds(const std::filesystem::path& file) {
  const db::Reader reader(file);
  std::vector<std::string> kinds;
  for (const db::StoredEvent& e : reader.events(reader.find_run("small")->id)) kinds.push_back(e.kind);
  return kinds;
}

// Trials of the run stored so far; 0 while the database is not there yet, or not readable
// yet (a write cut off by a killed writer waits for the next writer to roll it back).
inline int trial_count(const std::filesystem::path& file, const std::string& run_name = "small") {
  try {
    const db::Reader reader(file);
    const auto run = reader.find_run(run_name);
    return run ? run->trial_count : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

// Trials and blocks stored so far (a raced run goes on storing blocks after its last
// trial), 0 while the database is not there yet.
inline int stored_units(const std::filesystem::path& file) {
  try {
    const db::Reader reader(file);
    const auto run = reader.find_run("small");
    if (!run) return 0;
    int units = 0;
    for (const db::TrialSummary& t : reader.trials(run->id, db::TrialOrder::kNumber)) {
      // an ok trial's own matches are its training block 0; a failed trial has no block
      units += t.status == db::TrialStatus::kFailed ? 1 : t.training_blocks + t.final_blocks;
    }
    return units;
  } catch (const std::exception&) {
    return 0;
  }
}

inline void wait_for_units(const std::filesystem::path& file, int count) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (stored_units(file) < count) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "not " << count << " trials and blocks in " << file;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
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
inline std::filesystem::path reference_run(const TempDir& dir, const std::string& half_seconds = "5",
                                           const std::vector<std::string>& search = {}) {
  const std::filesystem::path file = dir / "reference.db";
  const auto run = teamtune(shell(tune_arguments(file, "2", half_seconds, search)) + " --quiet");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(stored_trials(file).size(), static_cast<std::size_t>(kTrials));
  return file;
}

}  // namespace teamtune::app::testing::tuning
