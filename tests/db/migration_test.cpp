// The upgrade of a real version-1 file to the current schema (docs/SCHEMA.md, "Versions
// and migrations"): every stored row kept, the new tables and columns filled as
// documented, the same schema as a file created new, and all of it or nothing.
//
// The version-1 file is made as a teamtune of schema version 1 made it: the first
// migration alone on a blank file, with that version's pragmas, then rows inserted with
// the statements of the version-1 writer (its columns only, nothing of version 2):
//   run 'overnight': 12 trials of 8 matches, trial 7 failed after 3; validations 'best'
//                    (a stored trial) and 'default' (a weights file); events
//   run 'quick':     interrupted after 5 trials of 4 matches
//   run 'single':    three 1-match trials (no standard error)
//   learning run 'approach' with 40 training and 10 held-out episodes
// Nothing of today's Writer touches it before the upgrade under test: a file written by
// today's code would only show that today's code agrees with itself.
#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/text.h"
#include "db/reader.h"
#include "db/schema.h"
#include "db/writer.h"
#include "tests/db/sample_records.h"
#include "tests/db/temp_dir.h"

namespace teamtune::db {
namespace {

using testing::file_bytes;
using testing::TempDir;

// A file of schema version 1, written through the SQL of version 1 only.
class VersionOneFile {
 public:
  explicit VersionOneFile(const std::filesystem::path& file)
      : database_(file.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE) {
    // what version 1's open_database set: WAL in the file, foreign keys per connection
    database_.exec("PRAGMA journal_mode = WAL");
    database_.exec("PRAGMA foreign_keys = ON");
    SQLite::Transaction transaction(database_, SQLite::TransactionBehavior::IMMEDIATE);
    database_.exec(std::string(detail::migrations().at(0)));
    database_.exec("PRAGMA application_id = " + std::to_string(detail::kApplicationId));
    database_.exec("PRAGMA user_version = 1");
    transaction.commit();
  }

  std::int64_t run(const RunSpec& spec) {
    SQLite::Statement insert(database_,
                             "INSERT INTO runs (name, algorithm, seed, config_json, git_commit, seeds_json) "
                             "VALUES (?, ?, ?, ?, ?, ?)");
    std::string seeds;
    for (const std::uint64_t seed : spec.seeds) seeds += (seeds.empty() ? "" : ",") + std::to_string(seed);
    insert.bind(1, spec.name);
    insert.bind(2, spec.algorithm);
    insert.bind(3, static_cast<std::int64_t>(spec.seed));
    insert.bind(4, spec.config_json);
    insert.bind(5, spec.git_commit);
    insert.bind(6, "[" + seeds + "]");
    insert.exec();
    return database_.getLastInsertRowid();
  }

  void status(std::int64_t run_id, RunStatus status) {
    SQLite::Statement update(database_,
                             "UPDATE runs SET status = ?2, ended_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
                             "WHERE run_id = ?1");
    update.bind(1, run_id);
    update.bind(2, std::string(to_string(status)));
    update.exec();
  }

  // The trial with its params and matches in one transaction, as version 1 stored it.
  std::int64_t trial(std::int64_t run_id, const TrialRecord& trial) {
    SQLite::Transaction transaction(database_, SQLite::TransactionBehavior::IMMEDIATE);
    SQLite::Statement insert(database_,
                             "INSERT INTO trials (run_id, number, params_hash, objective, standard_error, status, "
                             "failure_reason, match_count, wall_seconds) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
    insert.bind(1, run_id);
    insert.bind(2, trial.number);
    insert.bind(3, base::hash_hex(params_hash(trial.params)));
    bind_optional(insert, 4, trial.objective);
    bind_optional(insert, 5, trial.standard_error);
    insert.bind(6, std::string(to_string(trial.status)));
    if (trial.failure_reason.empty()) {
      insert.bind(7);
    } else {
      insert.bind(7, trial.failure_reason);
    }
    insert.bind(8, static_cast<std::int64_t>(trial.matches.size()));
    insert.bind(9, trial.wall_seconds);
    insert.exec();
    const std::int64_t trial_id = database_.getLastInsertRowid();
    for (const TrialParam& param : trial.params) {
      SQLite::Statement weight(database_,
                               "INSERT INTO trial_params (trial_id, situation, goal, value) VALUES (?, ?, ?, ?)");
      weight.bind(1, trial_id);
      weight.bind(2, param.situation);
      weight.bind(3, param.goal);
      weight.bind(4, param.value);
      weight.exec();
    }
    matches(1, trial_id, trial.matches);
    transaction.commit();
    return trial_id;
  }

  void validation(std::int64_t run_id, const ValidationRecord& validation) {
    SQLite::Transaction transaction(database_, SQLite::TransactionBehavior::IMMEDIATE);
    SQLite::Statement insert(database_,
                             "INSERT INTO validations (run_id, label, trial_id, weights_json, objective, "
                             "standard_error, match_count, wall_seconds) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    insert.bind(1, run_id);
    insert.bind(2, validation.label);
    bind_optional(insert, 3, validation.trial_id);
    if (validation.weights_json.empty()) {
      insert.bind(4);
    } else {
      insert.bind(4, validation.weights_json);
    }
    insert.bind(5, validation.objective);
    bind_optional(insert, 6, validation.standard_error);
    insert.bind(7, static_cast<std::int64_t>(validation.matches.size()));
    insert.bind(8, validation.wall_seconds);
    insert.exec();
    matches(2, database_.getLastInsertRowid(), validation.matches);
    transaction.commit();
  }

  void event(std::int64_t run_id, const std::string& kind, const std::string& detail_json) {
    SQLite::Statement insert(database_, "INSERT INTO events (run_id, kind, detail_json) VALUES (?, ?, ?)");
    insert.bind(1, run_id);
    insert.bind(2, kind);
    insert.bind(3, detail_json);
    insert.exec();
  }

  void learning_run(const std::string& name, int train_episodes, int eval_episodes) {
    SQLite::Transaction transaction(database_, SQLite::TransactionBehavior::IMMEDIATE);
    database_.exec("INSERT INTO learning_runs (name, algorithm, seed, config_json, git_commit) VALUES ('" + name +
                   "', 'reinforce-gng', 7, '{}', '')");
    const std::int64_t id = database_.getLastInsertRowid();
    SQLite::Statement insert(database_,
                             "INSERT INTO learning_episodes (learning_run_id, phase, number, trained_episodes, seed, "
                             "noise, total_reward, success, steps, time_to_kick) "
                             "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    sample::SplitMix64 random(7);
    for (int i = 1; i <= train_episodes + eval_episodes; ++i) {
      const bool eval = i > train_episodes;
      const bool success = random.uniform() < 0.5;
      insert.bind(1, id);
      insert.bind(2, eval ? "eval" : "train");
      insert.bind(3, eval ? i - train_episodes : i);
      insert.bind(4, eval ? train_episodes : i - 1);
      insert.bind(5, static_cast<std::int64_t>(i));
      insert.bind(6, eval && i % 2 == 0 ? 0.0 : 1.0);
      insert.bind(7, success ? 1 - random.uniform() * 0.5 : -random.uniform());
      insert.bind(8, success ? 1 : 0);
      insert.bind(9, 100 + random.below(400));
      if (success) {
        insert.bind(10, 2.5);
      } else {
        insert.bind(10);
      }
      insert.exec();
      insert.reset();
    }
    database_.exec("UPDATE learning_runs SET status = 'finished', ended_at = strftime('%Y-%m-%dT%H:%M:%fZ', 'now') "
                   "WHERE learning_run_id = " + std::to_string(id));
    transaction.commit();
  }

 private:
  template <typename T>
  static void bind_optional(SQLite::Statement& statement, int index, const std::optional<T>& value) {
    if (value) {
      statement.bind(index, *value);
    } else {
      statement.bind(index);
    }
  }

  // owner_column 1: a trial's matches, 2: a validation's (version 1 had no blocks)
  void matches(int owner_column, std::int64_t owner_id, const std::vector<MatchRow>& rows) {
    SQLite::Statement insert(database_,
                             "INSERT INTO matches (trial_id, validation_id, position, seed, opponent, side, goals_for, "
                             "goals_against, state_hash, stats_json, wall_seconds) "
                             "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const MatchRow& match = rows[i];
      insert.bind(owner_column, owner_id);
      insert.bind(3 - owner_column);
      insert.bind(3, static_cast<std::int64_t>(i + 1));
      insert.bind(4, static_cast<std::int64_t>(match.seed));
      insert.bind(5, match.opponent);
      insert.bind(6, std::string(to_string(match.side)));
      insert.bind(7, match.goals_for);
      insert.bind(8, match.goals_against);
      insert.bind(9, base::hash_hex(match.state_hash));
      insert.bind(10, match.stats_json);
      insert.bind(11, match.wall_seconds);
      insert.exec();
      insert.reset();
    }
  }

  SQLite::Database database_;
};

TrialRecord failed_trial(int number, int matches_played) {
  TrialRecord trial = sample::trial(number, 8);
  trial.status = TrialStatus::kFailed;
  trial.objective.reset();
  trial.standard_error.reset();
  trial.failure_reason = "worker 2 exited with signal 11";
  trial.matches.resize(static_cast<std::size_t>(matches_played));
  return trial;
}

// The contents the header of this file lists.
void write_version_one_file(const std::filesystem::path& file) {
  VersionOneFile old(file);
  const std::int64_t overnight = old.run(sample::run("overnight", 8));
  old.event(overnight, "started", R"({"workers":2})");
  std::int64_t best = 0;
  double best_objective = 0;
  for (int number = 1; number <= 12; ++number) {
    const TrialRecord trial = number == 7 ? failed_trial(7, 3) : sample::trial(number, 8);
    const std::int64_t id = old.trial(overnight, trial);
    if (trial.objective && (best == 0 || *trial.objective > best_objective)) {
      best = id;
      best_objective = *trial.objective;
    }
  }
  ValidationRecord validation;
  validation.label = "best";
  validation.trial_id = best;
  validation.objective = 0.75;
  validation.standard_error = 0.2;
  validation.wall_seconds = 12;
  for (int position = 1; position <= 6; ++position) validation.matches.push_back(sample::match(9000, position));
  old.validation(overnight, validation);
  validation.label = "default";
  validation.trial_id.reset();
  validation.weights_json = R"({"attack_ours": {"ball_near_goal": 1.0}})";
  validation.objective = 0.25;
  old.validation(overnight, validation);
  old.event(overnight, "finished", R"({"reason":"maxeval"})");
  old.status(overnight, RunStatus::kFinished);

  const std::int64_t quick = old.run(sample::run("quick", 4));
  old.event(quick, "started", "{}");
  for (int number = 1; number <= 5; ++number) old.trial(quick, sample::trial(number, 4));
  old.event(quick, "interrupted", R"({"signal":"SIGINT"})");
  old.status(quick, RunStatus::kInterrupted);

  const std::int64_t single = old.run(sample::run("single", 1));
  for (int number = 1; number <= 3; ++number) old.trial(single, sample::trial(number, 1));

  old.learning_run("approach", 40, 10);
}

template <typename Call>
std::string refusal(Call call) {
  try {
    call();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

// Every row of `sql` as text, each value exactly (doubles by their bits, as %a).
std::vector<std::string> rows(SQLite::Database& database, const std::string& sql) {
  std::vector<std::string> result;
  SQLite::Statement query(database, sql);
  while (query.executeStep()) {
    std::string row;
    for (int i = 0; i < query.getColumnCount(); ++i) {
      const SQLite::Column column = query.getColumn(i);
      std::string value;
      if (column.isNull()) {
        value = "NULL";
      } else if (column.isFloat()) {
        char text[64];
        std::snprintf(text, sizeof text, "%a", column.getDouble());
        value = text;
      } else {
        value = column.getString();
      }
      row += (i == 0 ? "" : "|") + value;
    }
    result.push_back(std::move(row));
  }
  return result;
}

std::vector<std::string> column_names(SQLite::Database& database, const std::string& table) {
  std::vector<std::string> names;
  SQLite::Statement query(database, "SELECT name FROM pragma_table_info(?)");
  query.bind(1, table);
  while (query.executeStep()) names.push_back(query.getColumn(0).getString());
  return names;
}

// All of `table` in `columns`, in a fixed order.
std::string select_all(const std::string& table, const std::vector<std::string>& columns) {
  std::string list;
  std::string order;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    list += (i == 0 ? "" : ", ") + columns[i];
    order += (i == 0 ? "" : ", ") + std::to_string(i + 1);
  }
  return "SELECT " + list + " FROM " + table + " ORDER BY " + order;
}

// The schema as SQLite stores it: every table, index and view with its SQL.
std::vector<std::string> schema(SQLite::Database& database) {
  return rows(database, "SELECT type, name, tbl_name, sql FROM sqlite_schema ORDER BY type, name");
}

// Every table and view of a file with the columns it has, and all their rows: what a
// migration must keep.
struct Contents {
  std::map<std::string, std::vector<std::string>> columns;
  std::map<std::string, std::vector<std::string>> rows;
};

Contents contents(const std::filesystem::path& file) {
  SQLite::Database database(file.string(), SQLite::OPEN_READONLY);
  Contents result;
  for (const std::string& name :
       rows(database, "SELECT name FROM sqlite_schema WHERE type IN ('table', 'view') ORDER BY name")) {
    result.columns[name] = column_names(database, name);
    result.rows[name] = rows(database, select_all(name, result.columns[name]));
  }
  return result;
}

// The user_version in a file's header, as a teamtune of any version reads it before
// opening anything (docs/SCHEMA.md, "What opening refuses").
int header_user_version(const std::filesystem::path& file) {
  const std::string bytes = file_bytes(file);
  const auto byte = [&bytes](std::size_t i) { return static_cast<unsigned char>(bytes.at(i)); };
  return (byte(60) << 24) | (byte(61) << 16) | (byte(62) << 8) | byte(63);
}

class SchemaMigrationTest : public ::testing::Test {
 protected:
  void SetUp() override { write_version_one_file(file_); }

  TempDir dir_;
  std::filesystem::path file_ = dir_ / "old.db";
};

TEST_F(SchemaMigrationTest, TheOldFileIsAVersionOneFileWithEveryKindOfRow) {
  // what the tests below upgrade: version 1 in the header and the pragma, the tables of
  // version 1 (no blocks, no chosen trial), a row in every table
  SQLite::Database old(file_.string(), SQLite::OPEN_READONLY);
  EXPECT_EQ(old.execAndGet("PRAGMA user_version").getInt(), 1);
  EXPECT_EQ(static_cast<std::uint32_t>(old.execAndGet("PRAGMA application_id").getInt64()), detail::kApplicationId);
  EXPECT_EQ(old.execAndGet("PRAGMA journal_mode").getString(), "wal");
  EXPECT_EQ(header_user_version(file_), 1);
  EXPECT_FALSE(old.tableExists("trial_blocks"));
  EXPECT_EQ(column_names(old, "matches").size(), 12U);
  EXPECT_EQ(column_names(old, "runs").size(), 10U);
  for (const char* table : {"runs", "trials", "trial_params", "matches", "validations", "events", "learning_runs",
                            "learning_episodes"}) {
    EXPECT_GT(old.execAndGet(std::string("SELECT count(*) FROM ") + table).getInt(), 0) << table;
  }
  EXPECT_EQ(old.execAndGet("SELECT count(*) FROM trials WHERE status = 'failed'").getInt(), 1);
  EXPECT_GT(old.execAndGet("SELECT count(*) FROM matches WHERE validation_id IS NOT NULL").getInt(), 0);
  EXPECT_GT(old.execAndGet("SELECT count(*) FROM trials WHERE standard_error IS NULL AND status = 'ok'").getInt(), 0);
}

TEST_F(SchemaMigrationTest, AReaderRefusesTheOldFileAndLeavesItAsItWas) {
  const std::string before = file_bytes(file_);
  const std::string message = refusal([&] { Reader reader(file_); });
  EXPECT_NE(message.find(file_.string() + ": schema version 1 is older than this teamtune's " +
                         std::to_string(detail::schema_version()) + "; opening it with a writing command upgrades it"),
            std::string::npos)
      << message;
  EXPECT_TRUE(file_bytes(file_) == before);
}

TEST_F(SchemaMigrationTest, OpeningForWritingUpgradesKeepingEveryRowAndFillingTheBlocks) {
  const Contents old = contents(file_);
  { Writer writer(file_); }

  // the header says version 2 once the writer is gone: a teamtune of version 1 reads it
  // there and refuses the file as newer than itself
  EXPECT_EQ(header_user_version(file_), 2);
  EXPECT_FALSE(std::filesystem::exists(file_.string() + "-wal"));

  // the same schema as a file created new
  const auto fresh_file = dir_ / "fresh.db";
  { Writer fresh(fresh_file); }
  SQLite::Database fresh(fresh_file.string(), SQLite::OPEN_READONLY);
  SQLite::Database migrated(file_.string(), SQLite::OPEN_READONLY);
  EXPECT_EQ(schema(migrated), schema(fresh));
  EXPECT_EQ(migrated.execAndGet("PRAGMA user_version").getInt(), detail::schema_version());

  // every table and view of version 1 still has its columns and every row it had, in
  // those columns: nothing dropped, nothing changed (trial_match_stats counts training
  // block 0, which is every match a version-1 trial has; run_overview's best is the
  // highest objective, as no run has a chosen trial)
  for (const auto& [name, columns] : old.columns) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(migrated.tableExists(name) ||
                migrated.execAndGet("SELECT count(*) FROM sqlite_schema WHERE type = 'view' AND name = '" + name + "'")
                        .getInt() == 1);
    EXPECT_EQ(rows(migrated, select_all(name, columns)), old.rows.at(name));
  }
  EXPECT_GT(old.rows.at("matches").size(), 100U);

  // a trial's matches are its training block 0, a validation's have no block
  EXPECT_EQ(migrated.execAndGet("SELECT count(*) FROM matches WHERE trial_id IS NOT NULL AND "
                                "(block_kind IS NOT 'training' OR block IS NOT 0)")
                .getInt(),
            0);
  EXPECT_EQ(migrated.execAndGet("SELECT count(*) FROM matches WHERE validation_id IS NOT NULL AND "
                                "(block_kind IS NOT NULL OR block IS NOT NULL)")
                .getInt(),
            0);
  // every ok trial has its training block 0, made of its own columns; a failed one none
  EXPECT_EQ(rows(migrated, "SELECT trial_id, objective, standard_error, match_count, wall_seconds, finished_at "
                           "FROM trials WHERE status = 'ok' ORDER BY trial_id"),
            rows(migrated, "SELECT trial_id, objective, standard_error, match_count, wall_seconds, finished_at "
                           "FROM trial_blocks WHERE kind = 'training' AND block = 0 ORDER BY trial_id"));
  EXPECT_EQ(migrated.execAndGet("SELECT count(*) FROM trial_blocks").getInt(),
            migrated.execAndGet("SELECT count(*) FROM trials WHERE status = 'ok'").getInt());
  EXPECT_EQ(migrated.execAndGet("SELECT count(*) FROM trial_blocks WHERE terms_json <> '{}'").getInt(), 0);
  EXPECT_EQ(migrated.execAndGet("SELECT count(*) FROM runs WHERE chosen_trial_id IS NOT NULL").getInt(), 0);
  EXPECT_EQ(migrated.execAndGet("SELECT count(*) FROM run_overview WHERE chosen <> 0").getInt(), 0);
  EXPECT_EQ(rows(migrated, "SELECT trial_id, training_blocks, final_blocks FROM trial_match_stats ORDER BY trial_id"),
            rows(migrated, "SELECT trial_id, status = 'ok', 0 FROM trials ORDER BY trial_id"));

  // and the readers see it so
  const Reader reader(file_);
  EXPECT_TRUE(reader.check().ok());
  int trials = 0;
  for (const RunSummary& run : reader.runs()) {
    EXPECT_FALSE(run.chosen);
    for (const TrialSummary& summary : reader.trials(run.id, TrialOrder::kNumber)) {
      ++trials;
      const auto trial = reader.trial(summary.id);
      const auto blocks = reader.blocks(summary.id, true);
      if (summary.status == TrialStatus::kFailed) {
        EXPECT_TRUE(blocks.empty()) << summary.id;
        EXPECT_EQ(summary.training_blocks, 0);
        EXPECT_EQ(trial->matches.size(), 3U);  // still the trial's own
        continue;
      }
      EXPECT_EQ(summary.training_blocks, 1);
      EXPECT_EQ(summary.final_blocks, 0);
      ASSERT_EQ(blocks.size(), 1U) << summary.id;
      EXPECT_EQ(blocks[0].objective, *summary.objective);
      EXPECT_EQ(blocks[0].standard_error, summary.standard_error);
      EXPECT_EQ(blocks[0].finished_at, summary.finished_at);
      ASSERT_EQ(blocks[0].matches.size(), trial->matches.size());
      EXPECT_EQ(static_cast<int>(trial->matches.size()), summary.match_count);
      for (std::size_t i = 0; i < trial->matches.size(); ++i) {
        EXPECT_EQ(blocks[0].matches[i].state_hash, trial->matches[i].state_hash);
      }
      EXPECT_EQ(summary.wins + summary.draws + summary.losses, summary.match_count);
    }
  }
  EXPECT_EQ(trials, 20);
}

TEST_F(SchemaMigrationTest, AnUpgradedFileGoesOnAsAnyOther) {
  { Writer writer(file_); }
  const std::vector<std::string> upgraded_schema = [this] {
    SQLite::Database database(file_.string(), SQLite::OPEN_READONLY);
    return schema(database);
  }();
  {
    Writer writer(file_);  // opening again migrates nothing
    // the interrupted run resumes: trial 6, then a race between its trials 5 and 6
    const RunHandle quick = writer.create_or_find_run(sample::run("quick", 4));
    EXPECT_FALSE(quick.created);
    EXPECT_EQ(quick.trial_count, 5);
    const std::int64_t sixth = writer.record_trial(quick.id, sample::trial(6, 4));
    const std::int64_t fifth = Reader(file_).trial_by_number(quick.id, 5)->summary.id;
    writer.record_block(fifth, sample::block(5, BlockKind::kFinal, 0, 4));
    writer.record_block(sixth, sample::block(6, BlockKind::kFinal, 0, 4));
    writer.set_chosen_trial(quick.id, fifth);
  }
  SQLite::Database database(file_.string(), SQLite::OPEN_READONLY);
  EXPECT_EQ(schema(database), upgraded_schema);
  const Reader reader(file_);
  EXPECT_TRUE(reader.check().ok());
  const auto quick = reader.find_run("quick");
  EXPECT_EQ(quick->trial_count, 6);
  EXPECT_TRUE(quick->chosen);
  EXPECT_EQ(quick->best_number, 5);
  const auto blocks = reader.blocks(quick->best_trial_id.value(), true);
  ASSERT_EQ(blocks.size(), 2U);  // its migrated training block 0 and its new final block 0
  EXPECT_EQ(blocks[0].terms_json, "{}");
  EXPECT_EQ(blocks[1].kind, BlockKind::kFinal);
  EXPECT_EQ(blocks[1].matches.size(), 4U);
}

TEST_F(SchemaMigrationTest, AnUpgradeThatFailsLeavesTheFileAtVersionOneWithEveryRow) {
  // a row version 1 allowed and version 2 does not (an ok trial that counts no match; no
  // teamtune wrote one) makes the upgrade fail after most of its steps
  {
    SQLite::Database raw(file_.string(), SQLite::OPEN_READWRITE);
    raw.exec("UPDATE trials SET match_count = 0 WHERE trial_id = 2");
  }
  const Contents before = contents(file_);
  const std::string message = refusal([&] { Writer writer(file_); });
  EXPECT_EQ(message.rfind(file_.string() + ": upgrading schema version 1 to " +
                              std::to_string(detail::schema_version()) +
                              " failed, the file is left at version 1: CHECK constraint failed",
                          0),
            0U)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  const Contents after = contents(file_);
  EXPECT_EQ(after.columns, before.columns);
  EXPECT_EQ(after.rows, before.rows);
  SQLite::Database raw(file_.string(), SQLite::OPEN_READONLY);
  EXPECT_EQ(raw.execAndGet("PRAGMA user_version").getInt(), 1);
  EXPECT_FALSE(raw.tableExists("trial_blocks"));
  EXPECT_FALSE(raw.tableExists("matches_v1"));
  EXPECT_EQ(raw.execAndGet("PRAGMA integrity_check").getString(), "ok");
}

}  // namespace
}  // namespace teamtune::db
