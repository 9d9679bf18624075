// Reading a trial database: the commands (runs, trials, best, report) and reports.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "db/records.h"

namespace teamtune::db {

// A read-only connection: it never creates a database and never writes to one, and it
// may run while the writer commits (WAL). Each call reads one consistent snapshot, so a
// trial is seen with all its matches or not at all. One thread at a time.
//
// Like every SQLite reader of a WAL database, opening may leave empty FILE-wal and
// FILE-shm files beside the database when no writer holds it open; they are SQLite's and
// harmless.
class Reader {
 public:
  // @throws std::invalid_argument naming the file when it is missing, not SQLite, another
  // application's, or of another schema version; the file is left untouched.
  explicit Reader(const std::filesystem::path& file);
  ~Reader();
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;

  const std::filesystem::path& file() const;

  // Every run, by run_id.
  std::vector<RunSummary> runs() const;
  // The run with this name; failing that, with this run_id when the text is a number.
  std::optional<RunSummary> find_run(std::string_view name_or_id) const;
  // The run find_run finds, for a command that names one.
  // @throws std::invalid_argument "<file>: no run named or numbered '<name_or_id>'" when there is none.
  RunSummary existing_run(std::string_view name_or_id) const;
  std::optional<RunDetail> run_detail(std::int64_t run_id) const;

  // A run's trials in `order`, the first `limit` of them when given (limit >= 1).
  std::vector<TrialSummary> trials(std::int64_t run_id, TrialOrder order = TrialOrder::kObjective,
                                   std::optional<int> limit = std::nullopt) const;
  // One trial with its weights and its own matches (training block 0).
  std::optional<TrialDetail> trial(std::int64_t trial_id) const;
  // The same by run and number: what resume-by-replay and reproduce look up.
  std::optional<TrialDetail> trial_by_number(std::int64_t run_id, int number) const;
  // A trial's weights, ordered by situation, then goal.
  std::vector<TrialParam> weights(std::int64_t trial_id) const;
  // Every stored weight of a run's trials in one read, as visit(trial_id, situation, goal,
  // value), each trial's weights one after another (trials in no promised order). The
  // views live during the call only. What a report of a long run reads instead of
  // weights() once per trial: one query instead of thousands.
  using WeightVisitor = std::function<void(std::int64_t, std::string_view, std::string_view, double)>;
  void visit_run_weights(std::int64_t run_id, const WeightVisitor& visit) const;
  // The stored blocks of a trial, training blocks first, each by number; with their
  // matches when asked. Empty for a failed or unknown trial.
  std::vector<StoredBlock> blocks(std::int64_t trial_id, bool with_matches = false) const;

  std::vector<BestSoFarPoint> best_so_far(std::int64_t run_id) const;
  // A text that changes whenever anything stored of the run changes (its row, trials,
  // blocks, events, validations), read in one snapshot: what a cache of a run's report
  // data compares. Nothing when there is no such run.
  std::optional<std::string> run_version(std::int64_t run_id) const;
  // Its counters and latest trials, read in one snapshot.
  RunActivity activity(std::int64_t run_id) const;
  std::vector<StoredEvent> events(std::int64_t run_id) const;
  std::vector<StoredValidation> validations(std::int64_t run_id) const;

  std::vector<LearningRunSummary> learning_runs() const;
  std::vector<LearningEpisode> learning_episodes(std::int64_t learning_run_id) const;

  // PRAGMA integrity_check and foreign_key_check, and every trial, block or validation
  // whose stored matches differ from its match_count. Reads the whole file.
  CheckReport check() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teamtune::db
