// The one writer of a trial database: the tuner's coordinator (docs/SCHEMA.md,
// docs/TUNING.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string_view>

#include "db/records.h"

namespace teamtune::db {

// Creates (or opens and migrates) a trial database and records runs, trials with their
// matches, events, validations and learning episodes. Every record_* call is one
// transaction: a reader, or the next open after a kill, sees all of it or none of it.
// Statements are prepared once and reused. One thread at a time; one writing process
// per database (readers may be many, see Reader).
//
// Bad input (a gap in trial numbers, an ok trial without objective, invalid JSON, a
// seed ≥ 2^63, a run name reused with another config, ...) throws std::invalid_argument
// naming the file, the record and the field; nothing of that call is stored. A SQLite
// failure (disk full, I/O error) throws std::runtime_error naming the file.
// When a commit counts as stored. Either way a crash never corrupts the database and
// never leaves part of a trial (WAL transactions are atomic).
enum class Durability {
  // PRAGMA synchronous = FULL: every commit waits for the disk (one fsync of the WAL),
  // so even a power loss loses at most the trial in flight. The default: a trial takes
  // seconds of matches, the fsync milliseconds.
  kSynced,
  // PRAGMA synchronous = NORMAL: the WAL is synced at checkpoints only. A killed process
  // loses nothing committed, a power loss may lose the last commits. For bulk loads.
  kProcessCrashSafe,
};

class Writer {
 public:
  // @throws std::invalid_argument when the file cannot be used (see detail::open_database):
  // not SQLite, another application's, a newer schema, a missing or read-only directory.
  explicit Writer(const std::filesystem::path& file, Durability durability = Durability::kSynced);
  ~Writer();
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;

  const std::filesystem::path& file() const;

  // The run named spec.name: created if missing, otherwise returned as stored (a resume)
  // provided algorithm, seed, seeds and config_json (compared as JSON values) are equal.
  RunHandle create_or_find_run(const RunSpec& spec);
  // Sets the status; a final status ('interrupted', 'finished', 'failed') also sets
  // ended_at, 'running' clears it.
  void set_run_status(std::int64_t run_id, RunStatus status);
  // Replaces the run's stored config (a run extended to a new budget; the tuner decides
  // what may change). config_json must be valid JSON.
  void set_run_config(std::int64_t run_id, const std::string& config_json);

  // Stores the trial with its params and all its matches; returns its trial_id.
  // trial.number must be the run's stored trial count + 1. An ok trial's matches are its
  // training block 0, stored with it (objective, standard error, terms_json, match count,
  // wall seconds: the trial's own).
  std::int64_t record_trial(std::int64_t run_id, const TrialRecord& trial);

  // Stores one more block of a stored ok trial with all its matches in one transaction;
  // refuses an unknown or failed trial, a (kind, block) the trial has, an empty block,
  // bad JSON or numbers, naming the field (std::invalid_argument).
  void record_block(std::int64_t trial_id, const BlockRecord& block);
  // The run's best, chosen by its final race: from then on the best trial of the run
  // (best_trial_per_run, run_overview, Reader::find_run/runs ... best_*) is this one. The
  // trial must belong to the run and be ok (a failed trial has no objective to be best
  // with). Calling it again replaces the choice.
  void set_chosen_trial(std::int64_t run_id, std::int64_t trial_id);

  // kind: 'started', 'resumed', 'interrupted', 'finished', 'failed', or any other word
  // the tuner documents; detail_json: a JSON value with the particulars.
  std::int64_t record_event(std::int64_t run_id, std::string_view kind, std::string_view detail_json = "{}");

  // Stores a validation with all its matches; returns its validation_id. The validated
  // trial, if any, must belong to the run.
  std::int64_t record_validation(std::int64_t run_id, const ValidationRecord& validation);

  LearningRunHandle create_or_find_learning_run(const LearningRunSpec& spec);
  void set_learning_run_status(std::int64_t learning_run_id, RunStatus status);
  // A batch of episodes in one transaction (a commit per episode would dominate short
  // episodes). Episode numbers are unique per run and phase.
  void record_learning_episodes(std::int64_t learning_run_id, std::span<const LearningEpisode> episodes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teamtune::db
