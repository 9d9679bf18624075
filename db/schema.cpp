#include "db/schema.h"

#include <SQLiteCpp/Exception.h>
#include <SQLiteCpp/Transaction.h>
#include <stdexcept>
#include <string>

#include "db/connection.h"

namespace teamtune::db::detail {
namespace {

// Version 1. Tables are STRICT (SQLite >= 3.37), so a value of the wrong type is an
// error instead of being stored as text; CHECKs keep the invariants readers rely on.
// Timestamps are ISO 8601 UTC text with milliseconds, which sqlite3, pandas and the
// date functions all read.
constexpr std::string_view kVersion1 = R"sql(
CREATE TABLE runs (
  run_id      INTEGER PRIMARY KEY,
  name        TEXT    NOT NULL UNIQUE CHECK (length(name) > 0),
  algorithm   TEXT    NOT NULL,
  seed        INTEGER NOT NULL CHECK (seed >= 0),
  seeds_json  TEXT    NOT NULL CHECK (json_valid(seeds_json) AND json_type(seeds_json) = 'array'),
  config_json TEXT    NOT NULL CHECK (json_valid(config_json)),
  status      TEXT    NOT NULL DEFAULT 'running'
                      CHECK (status IN ('running', 'interrupted', 'finished', 'failed')),
  git_commit  TEXT    NOT NULL DEFAULT '',
  started_at  TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  ended_at    TEXT
) STRICT;

CREATE TABLE trials (
  trial_id       INTEGER PRIMARY KEY,
  run_id         INTEGER NOT NULL REFERENCES runs (run_id) ON DELETE CASCADE,
  number         INTEGER NOT NULL CHECK (number >= 1),
  params_hash    TEXT    NOT NULL CHECK (length(params_hash) = 16),
  objective      REAL,
  standard_error REAL    CHECK (standard_error >= 0),
  status         TEXT    NOT NULL CHECK (status IN ('ok', 'failed')),
  failure_reason TEXT,
  match_count    INTEGER NOT NULL CHECK (match_count >= 0),
  wall_seconds   REAL    NOT NULL CHECK (wall_seconds >= 0),
  finished_at    TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  UNIQUE (run_id, number),
  CHECK ((status = 'ok') = (objective IS NOT NULL)),
  CHECK ((status = 'ok') = (failure_reason IS NULL))
) STRICT;
-- top-K by objective and the best trial per run read this index only
CREATE INDEX trials_by_objective ON trials (run_id, objective DESC, number);

CREATE TABLE trial_params (
  trial_id  INTEGER NOT NULL REFERENCES trials (trial_id) ON DELETE CASCADE,
  situation TEXT    NOT NULL CHECK (length(situation) > 0),
  goal      TEXT    NOT NULL CHECK (length(goal) > 0),
  value     REAL    NOT NULL,
  PRIMARY KEY (trial_id, situation, goal)
) STRICT, WITHOUT ROWID;

CREATE TABLE validations (
  validation_id  INTEGER PRIMARY KEY,
  run_id         INTEGER NOT NULL REFERENCES runs (run_id) ON DELETE CASCADE,
  label          TEXT    NOT NULL CHECK (length(label) > 0),
  trial_id       INTEGER REFERENCES trials (trial_id) ON DELETE CASCADE,
  weights_json   TEXT    CHECK (weights_json IS NULL OR json_valid(weights_json)),
  objective      REAL    NOT NULL,
  standard_error REAL    CHECK (standard_error >= 0),
  match_count    INTEGER NOT NULL CHECK (match_count >= 0),
  wall_seconds   REAL    NOT NULL CHECK (wall_seconds >= 0),
  finished_at    TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  -- the validated weights can always be recovered
  CHECK (trial_id IS NOT NULL OR weights_json IS NOT NULL)
) STRICT;
CREATE INDEX validations_by_run ON validations (run_id, validation_id);
CREATE INDEX validations_by_trial ON validations (trial_id);

CREATE TABLE matches (
  match_id      INTEGER PRIMARY KEY,
  trial_id      INTEGER REFERENCES trials (trial_id) ON DELETE CASCADE,
  validation_id INTEGER REFERENCES validations (validation_id) ON DELETE CASCADE,
  position      INTEGER NOT NULL CHECK (position >= 1),
  seed          INTEGER NOT NULL CHECK (seed >= 0),
  opponent      TEXT    NOT NULL CHECK (length(opponent) > 0),
  side          TEXT    NOT NULL CHECK (side IN ('left', 'right')),
  goals_for     INTEGER NOT NULL CHECK (goals_for >= 0),
  goals_against INTEGER NOT NULL CHECK (goals_against >= 0),
  state_hash    TEXT    NOT NULL CHECK (length(state_hash) = 16),
  stats_json    TEXT    NOT NULL CHECK (json_valid(stats_json)),
  wall_seconds  REAL    NOT NULL CHECK (wall_seconds >= 0),
  -- a match belongs to exactly one trial or one validation
  CHECK ((trial_id IS NULL) <> (validation_id IS NULL))
) STRICT;
CREATE UNIQUE INDEX matches_of_trial ON matches (trial_id, position);
CREATE UNIQUE INDEX matches_of_validation ON matches (validation_id, position);
-- covers the per-trial win/draw/loss and goal sums, so trial lists never read stats_json
CREATE INDEX matches_goals_by_trial ON matches (trial_id, goals_for, goals_against);

CREATE TABLE events (
  event_id    INTEGER PRIMARY KEY,
  run_id      INTEGER NOT NULL REFERENCES runs (run_id) ON DELETE CASCADE,
  kind        TEXT    NOT NULL CHECK (length(kind) > 0),
  at          TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  detail_json TEXT    NOT NULL DEFAULT '{}' CHECK (json_valid(detail_json))
) STRICT;
CREATE INDEX events_by_run ON events (run_id, event_id);

CREATE TABLE learning_runs (
  learning_run_id INTEGER PRIMARY KEY,
  name            TEXT    NOT NULL UNIQUE CHECK (length(name) > 0),
  algorithm       TEXT    NOT NULL,
  seed            INTEGER NOT NULL CHECK (seed >= 0),
  config_json     TEXT    NOT NULL CHECK (json_valid(config_json)),
  status          TEXT    NOT NULL DEFAULT 'running'
                          CHECK (status IN ('running', 'interrupted', 'finished', 'failed')),
  git_commit      TEXT    NOT NULL DEFAULT '',
  started_at      TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  ended_at        TEXT
) STRICT;

CREATE TABLE learning_episodes (
  learning_run_id  INTEGER NOT NULL REFERENCES learning_runs (learning_run_id) ON DELETE CASCADE,
  phase            TEXT    NOT NULL CHECK (phase IN ('train', 'eval')),
  number           INTEGER NOT NULL CHECK (number >= 1),
  trained_episodes INTEGER NOT NULL CHECK (trained_episodes >= 0),
  seed             INTEGER NOT NULL CHECK (seed >= 0),
  noise            REAL    NOT NULL CHECK (noise >= 0),
  total_reward     REAL    NOT NULL,
  success          INTEGER NOT NULL CHECK (success IN (0, 1)),
  steps            INTEGER NOT NULL CHECK (steps >= 0),
  time_to_kick     REAL    CHECK (time_to_kick >= 0),
  stats_json       TEXT    NOT NULL DEFAULT '{}' CHECK (json_valid(stats_json)),
  PRIMARY KEY (learning_run_id, phase, number)
) STRICT, WITHOUT ROWID;

-- the best trial of each run: highest objective, ties to the earlier trial
CREATE VIEW best_trial_per_run AS
SELECT r.run_id, r.name AS run_name, t.trial_id, t.number, t.objective, t.standard_error, t.params_hash
FROM runs AS r
JOIN trials AS t ON t.trial_id = (
  SELECT b.trial_id FROM trials AS b
  WHERE b.run_id = r.run_id AND b.objective IS NOT NULL
  ORDER BY b.objective DESC, b.number
  LIMIT 1);

-- one line per run: what `teamtune runs` prints
CREATE VIEW run_overview AS
SELECT r.run_id, r.name, r.algorithm, r.seed, r.status, r.git_commit, r.started_at, r.ended_at,
       (SELECT count(*) FROM trials AS t WHERE t.run_id = r.run_id) AS trials,
       -- objective IS NULL exactly when failed (a CHECK): counted in the index, not the table
       (SELECT count(*) FROM trials AS t WHERE t.run_id = r.run_id AND t.objective IS NULL) AS failed_trials,
       (SELECT t.finished_at FROM trials AS t WHERE t.run_id = r.run_id ORDER BY t.number DESC LIMIT 1)
         AS last_trial_at,
       b.trial_id AS best_trial_id, b.number AS best_number, b.objective AS best_objective,
       b.standard_error AS best_standard_error
FROM runs AS r
LEFT JOIN best_trial_per_run AS b ON b.run_id = r.run_id;

-- the convergence curve: every trial with the best objective among trials 1..number
CREATE VIEW best_so_far AS
SELECT t.run_id, t.number, t.trial_id, t.objective, t.standard_error,
       max(t.objective) OVER (PARTITION BY t.run_id ORDER BY t.number
                              ROWS BETWEEN UNBOUNDED PRECEDING AND CURRENT ROW) AS best_objective
FROM trials AS t;

-- the weights of every trial, one row per (situation, goal)
CREATE VIEW trial_weights AS
SELECT t.run_id, r.name AS run_name, t.trial_id, t.number, p.situation, p.goal, p.value
FROM trial_params AS p
JOIN trials AS t ON t.trial_id = p.trial_id
JOIN runs AS r ON r.run_id = t.run_id;

-- the weights as a situation x goal table: one row per situation, a JSON object goal -> value
-- (printed with 17 digits: SQLite's JSON functions would round doubles to 15)
CREATE VIEW trial_weight_matrix AS
SELECT p.trial_id, p.situation, json_group_object(p.goal, json(printf('%!.17g', p.value))) AS weights
FROM (SELECT * FROM trial_params ORDER BY trial_id, situation, goal) AS p
GROUP BY p.trial_id, p.situation;

-- the match outcomes of every trial, from the tuned team's side
CREATE VIEW trial_match_stats AS
SELECT t.run_id, t.trial_id, t.number, t.objective, t.standard_error,
       count(m.match_id) AS matches,
       coalesce(sum(m.goals_for > m.goals_against), 0) AS wins,
       coalesce(sum(m.goals_for = m.goals_against), 0) AS draws,
       coalesce(sum(m.goals_for < m.goals_against), 0) AS losses,
       coalesce(sum(m.goals_for), 0) AS goals_for,
       coalesce(sum(m.goals_against), 0) AS goals_against,
       avg(m.goals_for - m.goals_against) AS mean_goal_difference
FROM trials AS t
LEFT JOIN matches AS m ON m.trial_id = t.trial_id
GROUP BY t.trial_id;

-- learning results per run, phase and noise level
CREATE VIEW learning_summary AS
SELECT e.learning_run_id, l.name, e.phase, e.noise,
       count(*) AS episodes,
       avg(e.success) AS success_rate,
       avg(e.total_reward) AS mean_reward,
       avg(e.time_to_kick) AS mean_time_to_kick
FROM learning_episodes AS e
JOIN learning_runs AS l ON l.learning_run_id = e.learning_run_id
GROUP BY e.learning_run_id, e.phase, e.noise;
)sql";

// Version 2: racing (issue 18). A trial is played in blocks of K matches: training
// block 0 is its own evaluation (what trials.objective is), training blocks 1, 2, ...
// further passes on other seeds, final blocks 0, 1, ... the end-of-run race on fresh
// seeds, whose winner becomes the run's best (runs.chosen_trial_id).
//
// matches gains the block a trial's match belongs to. SQLite cannot add a table CHECK to
// an existing table, and a column CHECK added by ALTER TABLE is tested against the old
// rows before they can be updated, so the table is rebuilt (same match_id, same rows)
// rather than altered; the views over it are dropped first because renaming a table
// re-parses every view. Every stored trial's matches become its training block 0, and
// every ok trial gets its training block 0 row from its own columns (terms unknown: '{}').
constexpr std::string_view kVersion2 = R"sql(
DROP VIEW run_overview;
DROP VIEW best_trial_per_run;
DROP VIEW trial_match_stats;

-- the best trial chosen by the final race; NULL: the highest objective is the best
ALTER TABLE runs ADD COLUMN chosen_trial_id INTEGER REFERENCES trials (trial_id) ON DELETE SET NULL;

CREATE TABLE trial_blocks (
  trial_id       INTEGER NOT NULL REFERENCES trials (trial_id) ON DELETE CASCADE,
  kind           TEXT    NOT NULL CHECK (kind IN ('training', 'final')),
  block          INTEGER NOT NULL CHECK (block >= 0),
  objective      REAL    NOT NULL,
  standard_error REAL    CHECK (standard_error >= 0),
  terms_json     TEXT    NOT NULL DEFAULT '{}'
                         CHECK (json_valid(terms_json) AND json_type(terms_json) = 'object'),
  match_count    INTEGER NOT NULL CHECK (match_count >= 1),
  wall_seconds   REAL    NOT NULL CHECK (wall_seconds >= 0),
  finished_at    TEXT    NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  PRIMARY KEY (trial_id, kind, block)
) STRICT, WITHOUT ROWID;

ALTER TABLE matches RENAME TO matches_v1;
CREATE TABLE matches (
  match_id      INTEGER PRIMARY KEY,
  trial_id      INTEGER REFERENCES trials (trial_id) ON DELETE CASCADE,
  validation_id INTEGER REFERENCES validations (validation_id) ON DELETE CASCADE,
  position      INTEGER NOT NULL CHECK (position >= 1),
  seed          INTEGER NOT NULL CHECK (seed >= 0),
  opponent      TEXT    NOT NULL CHECK (length(opponent) > 0),
  side          TEXT    NOT NULL CHECK (side IN ('left', 'right')),
  goals_for     INTEGER NOT NULL CHECK (goals_for >= 0),
  goals_against INTEGER NOT NULL CHECK (goals_against >= 0),
  state_hash    TEXT    NOT NULL CHECK (length(state_hash) = 16),
  stats_json    TEXT    NOT NULL CHECK (json_valid(stats_json)),
  wall_seconds  REAL    NOT NULL CHECK (wall_seconds >= 0),
  -- last, so that queries of version 1 reading columns by position still work
  block_kind    TEXT    CHECK (block_kind IN ('training', 'final')),
  block         INTEGER CHECK (block >= 0),
  -- a match belongs to exactly one trial or one validation
  CHECK ((trial_id IS NULL) <> (validation_id IS NULL)),
  -- a trial's match to one of its blocks, a validation's to none
  CHECK ((block_kind IS NULL) = (trial_id IS NULL)),
  CHECK ((block IS NULL) = (trial_id IS NULL))
) STRICT;
INSERT INTO matches (match_id, trial_id, validation_id, position, seed, opponent, side, goals_for, goals_against,
                     state_hash, stats_json, wall_seconds, block_kind, block)
SELECT match_id, trial_id, validation_id, position, seed, opponent, side, goals_for, goals_against,
       state_hash, stats_json, wall_seconds,
       CASE WHEN trial_id IS NULL THEN NULL ELSE 'training' END,
       CASE WHEN trial_id IS NULL THEN NULL ELSE 0 END
FROM matches_v1;
DROP TABLE matches_v1;
CREATE UNIQUE INDEX matches_of_trial ON matches (trial_id, block_kind, block, position);
CREATE UNIQUE INDEX matches_of_validation ON matches (validation_id, position);
-- covers the per-trial win/draw/loss and goal sums of a block, so trial lists never read stats_json
CREATE INDEX matches_goals_by_trial ON matches (trial_id, block_kind, block, goals_for, goals_against);

INSERT INTO trial_blocks (trial_id, kind, block, objective, standard_error, terms_json, match_count, wall_seconds,
                          finished_at)
SELECT trial_id, 'training', 0, objective, standard_error, '{}', match_count, wall_seconds, finished_at
FROM trials WHERE status = 'ok';

-- the best trial of each run: the final race's choice, else the highest objective, ties
-- to the earlier trial
CREATE VIEW best_trial_per_run AS
SELECT r.run_id, r.name AS run_name, t.trial_id, t.number, t.objective, t.standard_error, t.params_hash,
       r.chosen_trial_id IS NOT NULL AS chosen
FROM runs AS r
JOIN trials AS t ON t.trial_id = coalesce(r.chosen_trial_id, (
  SELECT b.trial_id FROM trials AS b
  WHERE b.run_id = r.run_id AND b.objective IS NOT NULL
  ORDER BY b.objective DESC, b.number
  LIMIT 1));

-- one line per run: what `teamtune runs` prints
CREATE VIEW run_overview AS
SELECT r.run_id, r.name, r.algorithm, r.seed, r.status, r.git_commit, r.started_at, r.ended_at,
       (SELECT count(*) FROM trials AS t WHERE t.run_id = r.run_id) AS trials,
       -- objective IS NULL exactly when failed (a CHECK): counted in the index, not the table
       (SELECT count(*) FROM trials AS t WHERE t.run_id = r.run_id AND t.objective IS NULL) AS failed_trials,
       (SELECT t.finished_at FROM trials AS t WHERE t.run_id = r.run_id ORDER BY t.number DESC LIMIT 1)
         AS last_trial_at,
       b.trial_id AS best_trial_id, b.number AS best_number, b.objective AS best_objective,
       b.standard_error AS best_standard_error,
       r.chosen_trial_id IS NOT NULL AS chosen
FROM runs AS r
LEFT JOIN best_trial_per_run AS b ON b.run_id = r.run_id;

-- the match outcomes of every trial's own evaluation (training block 0, what the
-- objective was computed on), from the tuned team's side, and how many blocks it played
CREATE VIEW trial_match_stats AS
SELECT t.run_id, t.trial_id, t.number, t.objective, t.standard_error,
       count(m.match_id) AS matches,
       coalesce(sum(m.goals_for > m.goals_against), 0) AS wins,
       coalesce(sum(m.goals_for = m.goals_against), 0) AS draws,
       coalesce(sum(m.goals_for < m.goals_against), 0) AS losses,
       coalesce(sum(m.goals_for), 0) AS goals_for,
       coalesce(sum(m.goals_against), 0) AS goals_against,
       avg(m.goals_for - m.goals_against) AS mean_goal_difference,
       (SELECT count(*) FROM trial_blocks AS b WHERE b.trial_id = t.trial_id AND b.kind = 'training')
         AS training_blocks,
       (SELECT count(*) FROM trial_blocks AS b WHERE b.trial_id = t.trial_id AND b.kind = 'final') AS final_blocks
FROM trials AS t
LEFT JOIN matches AS m ON m.trial_id = t.trial_id AND m.block_kind = 'training' AND m.block = 0
GROUP BY t.trial_id;
)sql";

}  // namespace

const std::vector<std::string_view>& migrations() {
  static const std::vector<std::string_view> kMigrations{kVersion1, kVersion2};
  return kMigrations;
}

int schema_version() { return static_cast<int>(migrations().size()); }

void migrate(SQLite::Database& database, const std::filesystem::path& file) {
  // most opens find the current version: decide that without taking the write lock
  if (database.execAndGet("PRAGMA user_version").getInt() == schema_version()) return;
  SQLite::Transaction transaction(database, SQLite::TransactionBehavior::IMMEDIATE);
  // read again under the lock: another writer may have migrated meanwhile
  const int version = database.execAndGet("PRAGMA user_version").getInt();
  if (version > schema_version()) {
    throw std::invalid_argument(file.string() + ": schema version " + std::to_string(version) +
                                " is newer than this teamtune's " + std::to_string(schema_version()));
  }
  try {
    for (int next = version + 1; next <= schema_version(); ++next) {
      database.exec(std::string(migrations()[static_cast<std::size_t>(next - 1)]));
    }
  } catch (const SQLite::Exception& error) {
    // the transaction rolls back as it unwinds: the file keeps its version and its rows
    rethrow_sqlite_error(error, file,
                         "upgrading schema version " + std::to_string(version) + " to " +
                             std::to_string(schema_version()) + " failed, the file is left at version " +
                             std::to_string(version));
  }
  database.exec("PRAGMA application_id = " + std::to_string(kApplicationId));
  database.exec("PRAGMA user_version = " + std::to_string(schema_version()));
  transaction.commit();
}

}  // namespace teamtune::db::detail
