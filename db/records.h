// The plain records the trial database stores and returns (docs/SCHEMA.md).
//
// db/ depends on nothing else of ours: the tuner converts simcore::MatchResult and its
// own state into these structs. Everything is by value and uses std types only, so the
// headers of db/ pull in neither SQLite nor JSON libraries.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace teamtune::db {

// 'running' until the tuner says otherwise; a run killed with SIGKILL stays 'running'
// until it is resumed, which is why readers also show the time of its last trial.
enum class RunStatus { kRunning, kInterrupted, kFinished, kFailed };

// 'failed': the trial could not be evaluated (e.g. a worker crashed); its objective is
// absent and failure_reason says why.
enum class TrialStatus { kOk, kFailed };

// The side the tuned team played on.
enum class Side { kLeft, kRight };

// Learning episodes are either training episodes or held-out evaluation episodes.
enum class EpisodePhase { kTrain, kEval };

// The seeds a block of a trial was played on: the run's training seeds (block 0 is the
// trial's own evaluation, blocks 1, 2, ... further passes on other seeds) or the final
// race's fresh seeds.
enum class BlockKind { kTraining, kFinal };

// The names stored in the database ('running', 'ok', 'left', 'train', ...).
std::string_view to_string(RunStatus status);
std::string_view to_string(TrialStatus status);
std::string_view to_string(Side side);
std::string_view to_string(EpisodePhase phase);
std::string_view to_string(BlockKind kind);  // "training", "final"
// The inverse; throws std::invalid_argument naming `field` and the value.
RunStatus parse_run_status(std::string_view text, std::string_view field = "status");
TrialStatus parse_trial_status(std::string_view text, std::string_view field = "status");
Side parse_side(std::string_view text, std::string_view field = "side");
EpisodePhase parse_episode_phase(std::string_view text, std::string_view field = "phase");
BlockKind parse_block_kind(std::string_view text, std::string_view field = "kind");

// One weight of a trial: w_{goal, situation} (docs/DECISION.md, "Weights").
struct TrialParam {
  std::string situation;
  std::string goal;
  double value = 0;
};

// One match of a trial or a validation, from the tuned team's point of view.
struct MatchRow {
  std::uint64_t seed = 0;         // match seed; must be < 2^63 (SQLite integers are signed)
  std::string opponent;           // the opponent team's name, e.g. "chaser"
  Side side = Side::kLeft;
  int goals_for = 0;
  int goals_against = 0;
  std::uint64_t state_hash = 0;   // the match's final state hash (docs/DETERMINISM.md)
  std::string stats_json = "{}";  // the match statistics as a JSON object (MatchResult::to_json()["stats"])
  double wall_seconds = 0;        // s; not part of the result, only for throughput figures
};

// What the tuner hands over to record one evaluated trial.
struct TrialRecord {
  int number = 1;                          // the n-th evaluation of the run, from 1, without gaps
  std::vector<TrialParam> params;          // the weights the trial played with
  std::optional<double> objective;         // higher is better; required when status is ok
  std::optional<double> standard_error;    // of the objective; absent with fewer than 2 matches
  TrialStatus status = TrialStatus::kOk;
  std::string failure_reason;              // required when status is failed
  double wall_seconds = 0;                 // s, from the first match sent to the last result
  std::vector<MatchRow> matches;           // in the tuner's aggregation order
  // A JSON object: the mean of each objective term over the matches. Stored with the
  // trial's training block 0 when the trial is ok; a failed trial has no block, so it is
  // checked but not stored.
  std::string terms_json = "{}";
};

// One more block of a stored ok trial (Writer::record_block): K more matches on other
// training seeds, or on the final race's seeds.
struct BlockRecord {
  BlockKind kind = BlockKind::kTraining;
  int block = 0;                         // >= 0; (kind, block) unique per trial; training 0 is stored by record_trial
  double objective = 0;                  // the run's objective over the block's matches
  std::optional<double> standard_error;
  std::string terms_json = "{}";         // a JSON object: the mean of each objective term over the block's matches
  double wall_seconds = 0;
  std::vector<MatchRow> matches;         // in the tuner's plan order; at least one
};

// What the tuner hands over to create (or find, on resume) a run.
struct RunSpec {
  std::string name;                 // unique in the database
  std::string algorithm;            // NLopt's stable name, e.g. "LN_SBPLX"
  std::uint64_t seed = 0;            // the run seed (nlopt_srand), < 2^63
  std::vector<std::uint64_t> seeds;  // the training match seeds, for querying; config_json is the source of truth
  std::string config_json = "{}";   // the whole run config: seeds, opponents, match config, bounds, stopping
  std::string git_commit;           // the commit the binary was built from ("" if unknown)
};

// A run as the writer sees it after create_or_find_run.
struct RunHandle {
  std::int64_t id = 0;
  std::string name;
  RunStatus status = RunStatus::kRunning;
  int trial_count = 0;   // trials already stored; the next trial's number is trial_count + 1
  bool created = false;  // false: the run existed with the same config (a resume)
};

// A validation of one set of weights on held-out seeds (docs/TUNING.md).
struct ValidationRecord {
  std::string label;                      // e.g. "best", "default"
  std::optional<std::int64_t> trial_id;   // the validated trial's weights, or
  std::string weights_json;               // the validated weights file's JSON when not a stored trial's
  double objective = 0;                   // mean goal difference over the matches
  std::optional<double> standard_error;
  double wall_seconds = 0;                // s
  std::vector<MatchRow> matches;
};

// The learning task of the Mainz Rolling Brains team description, RoboCup 2005, §4
// (docs/LEARNING.md): a run and its episodes.
struct LearningRunSpec {
  std::string name;
  std::string algorithm;            // e.g. "reinforce-gng"
  std::uint64_t seed = 0;           // < 2^63
  std::string config_json = "{}";
  std::string git_commit;
};

struct LearningRunHandle {
  std::int64_t id = 0;
  std::string name;
  RunStatus status = RunStatus::kRunning;
  int train_episodes = 0;  // training episodes already stored
  bool created = false;
};

struct LearningEpisode {
  EpisodePhase phase = EpisodePhase::kTrain;
  int number = 1;                       // from 1 within the run and phase
  int trained_episodes = 0;             // training episodes completed before it (number - 1 for training)
  std::uint64_t seed = 0;               // episode seed, < 2^63
  double noise = 0;                     // noise multiplier the episode ran with (0 = exact)
  double total_reward = 0;
  bool success = false;                 // the kick condition was reached
  int steps = 0;
  std::optional<double> time_to_kick;   // s of simulated time, when successful
  std::string stats_json = "{}";        // anything else (network size, mean sigma, ...)
};

// ---- what readers return ----

struct RunSummary {
  std::int64_t id = 0;
  std::string name;
  std::string algorithm;
  std::uint64_t seed = 0;
  RunStatus status = RunStatus::kRunning;
  std::string git_commit;
  std::string started_at;                 // ISO 8601 UTC, e.g. 2026-12-14T17:21:04.123Z
  std::optional<std::string> ended_at;    // when the status last left 'running'
  std::optional<std::string> last_trial_at;
  int trial_count = 0;
  int failed_count = 0;
  // the final race's choice when there is one (chosen), else the highest objective,
  // ties to the earlier trial
  std::optional<std::int64_t> best_trial_id;
  std::optional<int> best_number;
  std::optional<double> best_objective;
  std::optional<double> best_standard_error;
  bool chosen = false;  // true when best_trial_id is the final race's choice rather than the highest objective
};

struct RunDetail {
  RunSummary summary;
  std::string config_json;
  std::vector<std::uint64_t> seeds;
};

// How far a run has got and how fast it goes (what `teamtune serve` shows beside a run):
// the stopping rules' counters and the finishing times of its latest trials.
struct RunActivity {
  int trials = 0;                // stored trials, failed ones included
  std::int64_t matches = 0;      // every stored match of its trials, race blocks included
  double trial_seconds = 0;      // wall time of its trials and race blocks, as --max-time counts it
  struct Finish {
    int number = 0;
    std::string finished_at;     // ISO 8601 UTC with milliseconds
  };
  std::vector<Finish> latest;    // the last trials by number (at most kLatestTrials), oldest first
  std::optional<std::string> session_start;  // the latest start or resume event (none: an older run)
  static constexpr int kLatestTrials = 50;
};

struct TrialSummary {
  std::int64_t id = 0;
  std::int64_t run_id = 0;
  int number = 0;
  std::uint64_t params_hash = 0;
  std::optional<double> objective;
  std::optional<double> standard_error;
  TrialStatus status = TrialStatus::kOk;
  std::string failure_reason;
  int match_count = 0;
  int wins = 0;
  int draws = 0;
  int losses = 0;
  int goals_for = 0;
  int goals_against = 0;
  double wall_seconds = 0;
  std::string finished_at;
  // blocks stored, training block 0 included (so 1/0 for an ok trial never raced, 0/0 for a failed trial)
  int training_blocks = 0;
  int final_blocks = 0;
};

// A stored block of a trial (Reader::blocks).
struct StoredBlock {
  BlockKind kind = BlockKind::kTraining;
  int block = 0;
  double objective = 0;
  std::optional<double> standard_error;
  std::string terms_json;
  int match_count = 0;
  double wall_seconds = 0;
  std::string finished_at;
  std::vector<MatchRow> matches;  // empty when not asked for
};

struct TrialDetail {
  TrialSummary summary;
  std::string run_name;
  std::vector<TrialParam> params;  // ordered by situation, then goal
  std::vector<MatchRow> matches;   // its own matches (training block 0), in the stored order
};

enum class TrialOrder {
  kObjective,  // highest objective first, failed trials last, ties by number
  kNumber,     // by trial number
};

struct BestSoFarPoint {
  int number = 0;
  std::optional<double> objective;
  std::optional<double> standard_error;
  std::optional<double> best_objective;  // the highest objective among trials 1..number
};

struct StoredEvent {
  std::int64_t id = 0;
  std::string kind;
  std::string at;
  std::string detail_json;
};

struct StoredValidation {
  std::int64_t id = 0;
  std::string label;
  std::optional<std::int64_t> trial_id;
  std::string weights_json;
  double objective = 0;
  std::optional<double> standard_error;
  double wall_seconds = 0;
  std::string finished_at;
  std::vector<MatchRow> matches;
};

struct LearningRunSummary {
  std::int64_t id = 0;
  std::string name;
  std::string algorithm;
  std::uint64_t seed = 0;
  RunStatus status = RunStatus::kRunning;
  std::string started_at;
  std::optional<std::string> ended_at;
  int train_episodes = 0;
  int eval_episodes = 0;
  std::optional<double> eval_success_rate;
};

// A block of a trial whose stored matches disagree with its row (Reader::check()).
struct IncompleteBlock {
  std::int64_t trial_id = 0;
  BlockKind kind = BlockKind::kTraining;
  int block = 0;
  int stored_matches = 0;          // the matches stored for the block
  std::optional<int> match_count;  // the row's; absent when matches of the block are stored but its row is not
};

// The outcome of Reader::check(): empty vectors mean a healthy database.
struct CheckReport {
  std::vector<std::string> integrity_errors;      // PRAGMA integrity_check lines other than "ok"
  int foreign_key_violations = 0;                 // PRAGMA foreign_key_check rows
  std::vector<std::int64_t> incomplete_trials;       // trials whose own (training block 0) matches ≠ match_count
  std::vector<std::int64_t> incomplete_validations;  // the same for validations
  // blocks whose stored matches ≠ match_count, and blocks with matches but no row (the
  // matches of a failed trial, which has no block row, are the trial's own)
  std::vector<IncompleteBlock> incomplete_blocks;
  bool ok() const {
    return integrity_errors.empty() && foreign_key_violations == 0 && incomplete_trials.empty() &&
           incomplete_validations.empty() && incomplete_blocks.empty();
  }
};

// The params hash the writer stores with every trial: XXH3-64 over the rows sorted by
// (situation, goal), each as situation bytes, a 0 byte, goal bytes, a 0 byte and the 8
// bytes of the value's IEEE-754 bit pattern, little-endian, -0.0 taken as 0.0 (SQLite
// stores -0.0 as 0.0). Bit-identical weights give the same hash, so resume-by-replay can
// check a re-asked point cheaply.
std::uint64_t params_hash(std::span<const TrialParam> params);


}  // namespace teamtune::db
