#include "db/writer.h"

#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/field_error.h"
#include "base/files.h"
#include "base/text.h"
#include "db/connection.h"
#include "db/statement_use.h"

namespace teamtune::db {
namespace {

namespace fs = std::filesystem;
using detail::rethrow_sqlite_error;
using detail::Use;

constexpr std::uint64_t kMaxSeed = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());

// A text value as messages quote it: JSON-escaped, shortened.
std::string shown(const std::string& text) { return base::shown_json(nlohmann::json(text)); }

// Where a field of bad input sits: the file and the record, as the source of a
// base::field_error ("<file>: <record>: <field> = <value>: <problem>").
class Place {
 public:
  Place(const fs::path& file, std::string record)
      : record_(std::move(record)), source_(file.string() + ": " + record_) {}
  const std::string& record() const { return record_; }
  const std::string& source() const { return source_; }

  [[noreturn]] void fail(std::string_view field, std::string_view value, std::string_view problem) const {
    throw base::field_error(source_, field, value, problem);
  }
  // a field without one value to quote (absent, or a whole document)
  [[noreturn]] void fail(std::string_view field, std::string_view problem) const {
    throw base::field_error(source_, field, problem);
  }
  // the record as a whole
  [[noreturn]] void fail(std::string_view problem) const { throw base::field_error(source_, "", problem); }

  void seed(std::string_view field, std::uint64_t value) const {
    if (value > kMaxSeed) fail(field, std::to_string(value), "must be < 2^63 (SQLite integers are signed)");
  }
  void text(std::string_view field, const std::string& value) const {
    if (value.empty()) fail(field, "\"\"", "must not be empty");
  }
  void json(std::string_view field, const std::string& value) const {
    if (!nlohmann::json::accept(value)) fail(field, shown(value), "not valid JSON");
  }
  void json_object(std::string_view field, const std::string& value) const {
    json(field, value);
    if (!nlohmann::json::parse(value).is_object()) fail(field, shown(value), "must be a JSON object");
  }
  void finite(std::string_view field, double value) const {
    if (!std::isfinite(value)) fail(field, base::shown_number(value), "must be a finite number");
  }
  void non_negative(std::string_view field, double value) const {
    if (!(std::isfinite(value) && value >= 0)) fail(field, base::shown_number(value), "must be a finite number >= 0");
  }

 private:
  std::string record_;
  std::string source_;
};

void check_match(const Place& place, std::size_t index, const MatchRow& match) {
  const std::string prefix = "matches[" + std::to_string(index) + "].";
  place.seed(prefix + "seed", match.seed);
  place.text(prefix + "opponent", match.opponent);
  if (match.goals_for < 0) place.fail(prefix + "goals_for", std::to_string(match.goals_for), "must be >= 0");
  if (match.goals_against < 0) {
    place.fail(prefix + "goals_against", std::to_string(match.goals_against), "must be >= 0");
  }
  place.json(prefix + "stats_json", match.stats_json);
  place.non_negative(prefix + "wall_seconds", match.wall_seconds);
}

void check_params(const Place& place, const std::vector<TrialParam>& params) {
  if (params.empty()) place.fail("params", "[]", "a trial stores the weights it played with");
  std::vector<std::pair<std::string_view, std::string_view>> keys;
  keys.reserve(params.size());
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string prefix = "params[" + std::to_string(i) + "].";
    place.text(prefix + "situation", params[i].situation);
    place.text(prefix + "goal", params[i].goal);
    place.finite(prefix + "value", params[i].value);
    keys.emplace_back(params[i].situation, params[i].goal);
  }
  std::sort(keys.begin(), keys.end());
  const auto twice = std::adjacent_find(keys.begin(), keys.end());
  if (twice != keys.end()) {
    place.fail("params", shown(std::string(twice->first) + "/" + std::string(twice->second)),
               "the same (situation, goal) twice");
  }
}

void check_trial(const Place& place, const TrialRecord& trial) {
  check_params(place, trial.params);
  if (trial.status == TrialStatus::kOk) {
    if (!trial.objective) place.fail("objective", "none", "an ok trial needs an objective");
    place.finite("objective", *trial.objective);
    if (!trial.failure_reason.empty()) {
      place.fail("failure_reason", shown(trial.failure_reason), "only a failed trial has one");
    }
    if (trial.matches.empty()) place.fail("matches", "[]", "an ok trial needs at least one match");
  } else {
    if (trial.objective) {
      place.fail("objective", base::shown_number(*trial.objective), "a failed trial has no objective");
    }
    place.text("failure_reason", trial.failure_reason);
  }
  if (trial.standard_error) place.non_negative("standard_error", *trial.standard_error);
  place.non_negative("wall_seconds", trial.wall_seconds);
  place.json_object("terms_json", trial.terms_json);
  for (std::size_t i = 0; i < trial.matches.size(); ++i) check_match(place, i, trial.matches[i]);
}

void check_block(const Place& place, const BlockRecord& block) {
  if (block.block < 0) place.fail("block", std::to_string(block.block), "must be >= 0");
  if (block.kind == BlockKind::kTraining && block.block == 0) {
    place.fail("block", "0", "training block 0 is the trial's own evaluation, stored by record_trial");
  }
  place.finite("objective", block.objective);
  if (block.standard_error) place.non_negative("standard_error", *block.standard_error);
  place.json_object("terms_json", block.terms_json);
  place.non_negative("wall_seconds", block.wall_seconds);
  if (block.matches.empty()) place.fail("matches", "[]", "a block needs at least one match");
  for (std::size_t i = 0; i < block.matches.size(); ++i) check_match(place, i, block.matches[i]);
}

// "training block 2"
std::string block_name(BlockKind kind, int block) {
  return std::string(to_string(kind)) + " block " + std::to_string(block);
}

void check_episode(const Place& place, std::size_t index, const LearningEpisode& episode) {
  const std::string prefix = "episodes[" + std::to_string(index) + "].";
  if (episode.number < 1) place.fail(prefix + "number", std::to_string(episode.number), "must be >= 1");
  if (episode.trained_episodes < 0) {
    place.fail(prefix + "trained_episodes", std::to_string(episode.trained_episodes), "must be >= 0");
  }
  place.seed(prefix + "seed", episode.seed);
  place.non_negative(prefix + "noise", episode.noise);
  place.finite(prefix + "total_reward", episode.total_reward);
  if (episode.steps < 0) place.fail(prefix + "steps", std::to_string(episode.steps), "must be >= 0");
  if (episode.time_to_kick) place.non_negative(prefix + "time_to_kick", *episode.time_to_kick);
  place.json(prefix + "stats_json", episode.stats_json);
}

void bind_optional(SQLite::Statement& statement, int index, const std::optional<double>& value) {
  if (value) {
    statement.bind(index, *value);
  } else {
    statement.bind(index);
  }
}

std::string seeds_json(const std::vector<std::uint64_t>& seeds) { return nlohmann::json(seeds).dump(); }

// The first difference between two JSON documents as "<pointer>: stored X, given Y".
std::string first_difference(const nlohmann::json& stored, const nlohmann::json& given) {
  const nlohmann::json patch = nlohmann::json::diff(stored, given);
  if (patch.empty()) return "";
  const nlohmann::json::json_pointer pointer(patch[0]["path"].get<std::string>());
  const auto at = [&pointer](const nlohmann::json& document) {
    return document.contains(pointer) ? document.at(pointer).dump() : std::string("(absent)");
  };
  return (pointer.empty() ? std::string("/") : pointer.to_string()) + ": stored " + at(stored) + ", given " + at(given);
}

// What a tuning run and a learning run share when they are created or found again: the
// fields of their specs, ...
struct RunKey {
  std::string_view kind;  // "run" or "learning run", in messages
  const std::string& name;
  const std::string& algorithm;
  std::uint64_t seed;
  const std::string& config_json;
  const std::string& git_commit;
  const std::vector<std::uint64_t>* seeds;  // a tuning run's match seeds; nullptr for a learning run
};

// ... and the statements of their tables, whose columns line up for the shared fields.
struct RunTable {
  SQLite::Database& database;
  std::string_view status_column;  // names the column when a stored status is unreadable
  SQLite::Statement& find;         // by name: id, algorithm, seed, config_json, status[, seeds_json]
  SQLite::Statement& insert;       // name, algorithm, seed, config_json, git_commit[, seeds_json]
  SQLite::Statement& count;        // by id: what the run has stored (trials, training episodes)
};

// A run as create_or_find leaves it.
struct FoundRun {
  std::int64_t id = 0;
  RunStatus status = RunStatus::kRunning;
  int stored = 0;  // the count of RunTable::count
  bool created = false;
};

void check_run_key(const Place& place, const RunKey& key) {
  place.text("name", key.name);
  place.text("algorithm", key.algorithm);
  place.seed("seed", key.seed);
  if (key.seeds) {
    for (std::size_t i = 0; i < key.seeds->size(); ++i) place.seed("seeds[" + std::to_string(i) + "]", (*key.seeds)[i]);
  }
  place.json("config_json", key.config_json);
}

// A name found again must be the same run (a resume); anything else is refused, so that
// two different searches never share their rows.
void check_same_run(const Place& place, const RunKey& key, SQLite::Statement& stored) {
  const std::string stored_algorithm = stored.getColumn(1).getString();
  const auto stored_seed = static_cast<std::uint64_t>(stored.getColumn(2).getInt64());
  const auto stored_config = base::parse_json_text(stored.getColumn(3).getString(), place.source() + ": config_json");
  const std::string advice = "; a different " + std::string(key.kind) + " needs a new name";
  if (stored_algorithm != key.algorithm) {
    place.fail("algorithm", shown(key.algorithm), "the stored run has " + shown(stored_algorithm) + advice);
  }
  if (stored_seed != key.seed) {
    place.fail("seed", std::to_string(key.seed), "the stored run has " + std::to_string(stored_seed) + advice);
  }
  if (key.seeds) {
    const auto stored_seeds = base::parse_json_text(stored.getColumn(5).getString(), place.source() + ": seeds_json");
    if (stored_seeds != nlohmann::json(*key.seeds)) {
      place.fail("seeds", seeds_json(*key.seeds), "the stored run has " + stored_seeds.dump() + advice);
    }
  }
  const std::string difference = first_difference(stored_config, nlohmann::json::parse(key.config_json));
  if (!difference.empty()) place.fail("config_json", "differs at " + difference + advice);
}

// The stored run of that name, checked to be the same run; nullopt when there is none.
std::optional<FoundRun> find_stored_run(const Place& place, const RunTable& table, const RunKey& key) {
  Use find(table.find);
  find->bind(1, key.name);
  if (!find->executeStep()) return std::nullopt;
  FoundRun run;
  run.id = find->getColumn(0).getInt64();
  run.status = parse_run_status(find->getColumn(4).getString(), table.status_column);
  check_same_run(place, key, *find);
  return run;
}

std::int64_t insert_new_run(const RunTable& table, const RunKey& key) {
  Use insert(table.insert);
  insert->bind(1, key.name);
  insert->bind(2, key.algorithm);
  insert->bind(3, static_cast<std::int64_t>(key.seed));
  insert->bind(4, key.config_json);
  insert->bind(5, key.git_commit);
  if (key.seeds) insert->bind(6, seeds_json(*key.seeds));
  insert->exec();
  return table.database.getLastInsertRowid();
}

int stored_count(const RunTable& table, std::int64_t id) {
  Use count(table.count);
  count->bind(1, id);
  count->executeStep();
  return count->getColumn(0).getInt();
}

// The steps of Writer::create_or_find_run and create_or_find_learning_run, in one
// transaction: another writer cannot create the same name in between.
FoundRun create_or_find(const fs::path& file, const RunTable& table, const RunKey& key) {
  const Place place(file, std::string(key.kind) + " '" + key.name + "'");
  check_run_key(place, key);
  try {
    SQLite::Transaction transaction(table.database, SQLite::TransactionBehavior::IMMEDIATE);
    FoundRun run;
    if (const std::optional<FoundRun> stored = find_stored_run(place, table, key)) {
      run = *stored;
      run.stored = stored_count(table, run.id);
    } else {
      run.id = insert_new_run(table, key);
      run.created = true;
    }
    transaction.commit();
    return run;
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, file, "creating or finding " + place.record());
  }
}

SQLite::Database open_for_writing(const fs::path& file, Durability durability) {
  SQLite::Database database = detail::open_database(file, detail::OpenMode::kWrite);
  database.exec(durability == Durability::kSynced ? "PRAGMA synchronous = FULL" : "PRAGMA synchronous = NORMAL");
  return database;
}

}  // namespace

struct Writer::Impl {
  Impl(const fs::path& path, Durability durability)
      : file(path),
        database(open_for_writing(path, durability)),
        find_run(database, "SELECT run_id, algorithm, seed, config_json, status, seeds_json FROM runs WHERE name = ?"),
        insert_run(database,
                   "INSERT INTO runs (name, algorithm, seed, config_json, git_commit, seeds_json) "
                   "VALUES (?, ?, ?, ?, ?, ?)"),
        run_name(database, "SELECT name FROM runs WHERE run_id = ?"),
        last_trial(database, "SELECT count(*), coalesce(max(number), 0) FROM trials WHERE run_id = ?"),
        set_status(database,
                   "UPDATE runs SET status = ?2, ended_at = CASE WHEN ?2 = 'running' THEN NULL "
                   "ELSE strftime('%Y-%m-%dT%H:%M:%fZ', 'now') END WHERE run_id = ?1"),
        insert_trial(database,
                     "INSERT INTO trials (run_id, number, params_hash, objective, standard_error, status, "
                     "failure_reason, match_count, wall_seconds) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)"),
        insert_param(database, "INSERT INTO trial_params (trial_id, situation, goal, value) VALUES (?, ?, ?, ?)"),
        insert_match(database,
                     "INSERT INTO matches (trial_id, validation_id, block_kind, block, position, seed, opponent, side, "
                     "goals_for, goals_against, state_hash, stats_json, wall_seconds) "
                     "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"),
        // block 0 copies the trial's row, so the two can never disagree
        insert_own_block(database,
                         "INSERT INTO trial_blocks (trial_id, kind, block, objective, standard_error, terms_json, "
                         "match_count, wall_seconds, finished_at) SELECT trial_id, 'training', 0, objective, "
                         "standard_error, ?2, match_count, wall_seconds, finished_at FROM trials WHERE trial_id = ?1"),
        insert_block(database,
                     "INSERT INTO trial_blocks (trial_id, kind, block, objective, standard_error, terms_json, "
                     "match_count, wall_seconds) VALUES (?, ?, ?, ?, ?, ?, ?, ?)"),
        has_block(database, "SELECT 1 FROM trial_blocks WHERE trial_id = ? AND kind = ? AND block = ?"),
        find_trial(database,
                   "SELECT t.run_id, t.number, t.status, r.name FROM trials AS t JOIN runs AS r ON r.run_id = t.run_id "
                   "WHERE t.trial_id = ?"),
        set_chosen(database, "UPDATE runs SET chosen_trial_id = ?2 WHERE run_id = ?1"),
        set_config(database, "UPDATE runs SET config_json = ?2 WHERE run_id = ?1"),
        insert_event(database, "INSERT INTO events (run_id, kind, detail_json) VALUES (?, ?, ?)"),
        trial_run(database, "SELECT run_id FROM trials WHERE trial_id = ?"),
        insert_validation(database,
                          "INSERT INTO validations (run_id, label, trial_id, weights_json, objective, "
                          "standard_error, match_count, wall_seconds) VALUES (?, ?, ?, ?, ?, ?, ?, ?)"),
        find_learning_run(database,
                          "SELECT learning_run_id, algorithm, seed, config_json, status FROM learning_runs "
                          "WHERE name = ?"),
        insert_learning_run(database,
                            "INSERT INTO learning_runs (name, algorithm, seed, config_json, git_commit) "
                            "VALUES (?, ?, ?, ?, ?)"),
        learning_run_name(database, "SELECT name FROM learning_runs WHERE learning_run_id = ?"),
        count_train_episodes(database,
                             "SELECT count(*) FROM learning_episodes WHERE learning_run_id = ? AND phase = 'train'"),
        set_learning_status(database,
                            "UPDATE learning_runs SET status = ?2, ended_at = CASE WHEN ?2 = 'running' THEN NULL "
                            "ELSE strftime('%Y-%m-%dT%H:%M:%fZ', 'now') END WHERE learning_run_id = ?1"),
        insert_episode(database,
                       "INSERT INTO learning_episodes (learning_run_id, phase, number, trained_episodes, seed, "
                       "noise, total_reward, success, steps, time_to_kick, stats_json) "
                       "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)") {}

  // "run 'name'", or bad input when there is no such run
  std::string run_label(std::int64_t run_id) {
    Use query(run_name);
    query->bind(1, run_id);
    if (!query->executeStep()) {
      throw base::field_error(file.string(), "run_id", std::to_string(run_id), "no such run");
    }
    return "run '" + query->getColumn(0).getString() + "'";
  }

  std::string learning_run_label(std::int64_t learning_run_id) {
    Use query(learning_run_name);
    query->bind(1, learning_run_id);
    if (!query->executeStep()) {
      throw base::field_error(file.string(), "learning_run_id", std::to_string(learning_run_id),
                              "no such learning run");
    }
    return "learning run '" + query->getColumn(0).getString() + "'";
  }

  // A stored trial as record_block and set_chosen_trial look it up.
  struct StoredTrial {
    std::int64_t run_id = 0;
    int number = 0;
    TrialStatus status = TrialStatus::kOk;
    std::string label;  // "trial 3 of run 'name'"
  };

  std::optional<StoredTrial> find_stored_trial(std::int64_t trial_id) {
    Use query(find_trial);
    query->bind(1, trial_id);
    if (!query->executeStep()) return std::nullopt;
    StoredTrial trial;
    trial.run_id = query->getColumn(0).getInt64();
    trial.number = query->getColumn(1).getInt();
    trial.status = parse_trial_status(query->getColumn(2).getString(), "trials.status");
    trial.label = "trial " + std::to_string(trial.number) + " of run '" + query->getColumn(3).getString() + "'";
    return trial;
  }

  // The trial, or bad input when there is no such trial
  StoredTrial stored_trial(std::int64_t trial_id) {
    std::optional<StoredTrial> trial = find_stored_trial(trial_id);
    if (!trial) throw base::field_error(file.string(), "trial_id", std::to_string(trial_id), "no such trial");
    return *trial;
  }

  // Whose matches: a block of a trial, or a validation (whose matches have no block).
  struct MatchOwner {
    std::int64_t trial_id = 0;       // 0: a validation's
    std::int64_t validation_id = 0;  // 0: a trial's
    BlockKind kind = BlockKind::kTraining;
    int block = 0;
  };

  void add_matches(const MatchOwner& owner, const std::vector<MatchRow>& matches) {
    for (std::size_t i = 0; i < matches.size(); ++i) {
      const MatchRow& match = matches[i];
      Use insert(insert_match);
      if (owner.trial_id != 0) {
        insert->bind(1, owner.trial_id);
        insert->bind(2);
        insert->bindNoCopy(3, to_string(owner.kind).data());
        insert->bind(4, owner.block);
      } else {
        insert->bind(1);
        insert->bind(2, owner.validation_id);
        insert->bind(3);
        insert->bind(4);
      }
      insert->bind(5, static_cast<std::int64_t>(i + 1));
      insert->bind(6, static_cast<std::int64_t>(match.seed));
      insert->bindNoCopy(7, match.opponent);
      insert->bindNoCopy(8, to_string(match.side).data());
      insert->bind(9, match.goals_for);
      insert->bind(10, match.goals_against);
      insert->bind(11, base::hash_hex(match.state_hash));
      insert->bindNoCopy(12, match.stats_json);
      insert->bind(13, match.wall_seconds);
      insert->exec();
    }
  }

  fs::path file;
  // declared before the statements: they must be finalised before the connection closes
  SQLite::Database database;
  SQLite::Statement find_run;
  SQLite::Statement insert_run;
  SQLite::Statement run_name;
  SQLite::Statement last_trial;
  SQLite::Statement set_status;
  SQLite::Statement insert_trial;
  SQLite::Statement insert_param;
  SQLite::Statement insert_match;
  SQLite::Statement insert_own_block;
  SQLite::Statement insert_block;
  SQLite::Statement has_block;
  SQLite::Statement find_trial;
  SQLite::Statement set_chosen;
  SQLite::Statement set_config;
  SQLite::Statement insert_event;
  SQLite::Statement trial_run;
  SQLite::Statement insert_validation;
  SQLite::Statement find_learning_run;
  SQLite::Statement insert_learning_run;
  SQLite::Statement learning_run_name;
  SQLite::Statement count_train_episodes;
  SQLite::Statement set_learning_status;
  SQLite::Statement insert_episode;
};

Writer::Writer(const fs::path& file, Durability durability) {
  try {
    impl_ = std::make_unique<Impl>(file, durability);
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, file, "preparing the writer's statements");
  }
}

Writer::~Writer() = default;
Writer::Writer(Writer&&) noexcept = default;
Writer& Writer::operator=(Writer&&) noexcept = default;

const fs::path& Writer::file() const { return impl_->file; }

RunHandle Writer::create_or_find_run(const RunSpec& spec) {
  Impl& w = *impl_;
  const RunTable table{w.database, "runs.status", w.find_run, w.insert_run, w.last_trial};
  const FoundRun run = create_or_find(
      w.file, table, {"run", spec.name, spec.algorithm, spec.seed, spec.config_json, spec.git_commit, &spec.seeds});
  return {.id = run.id, .name = spec.name, .status = run.status, .trial_count = run.stored, .created = run.created};
}

void Writer::set_run_status(std::int64_t run_id, RunStatus status) {
  Impl& w = *impl_;
  const std::string run = w.run_label(run_id);
  try {
    Use update(w.set_status);
    update->bind(1, run_id);
    update->bind(2, std::string(to_string(status)));
    update->exec();
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, w.file, "setting the status of " + run);
  }
}

void Writer::set_run_config(std::int64_t run_id, const std::string& config_json) {
  Impl& w = *impl_;
  const Place place(w.file, "the config of " + w.run_label(run_id));
  place.json("config_json", config_json);
  try {
    Use update(w.set_config);
    update->bind(1, run_id);
    update->bind(2, config_json);
    update->exec();
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, w.file, "setting " + place.record());
  }
}

std::int64_t Writer::record_trial(std::int64_t run_id, const TrialRecord& trial) {
  Impl& w = *impl_;
  const Place place(w.file, "trial " + std::to_string(trial.number) + " of " + w.run_label(run_id));
  check_trial(place, trial);
  try {
    SQLite::Transaction transaction(w.database, SQLite::TransactionBehavior::IMMEDIATE);
    {
      Use last(w.last_trial);
      last->bind(1, run_id);
      last->executeStep();
      const int expected = last->getColumn(1).getInt() + 1;
      if (trial.number != expected) {
        place.fail("number", std::to_string(trial.number),
                   "the run has " + std::to_string(last->getColumn(0).getInt()) + " trials, the next is " +
                       std::to_string(expected));
      }
    }
    std::int64_t trial_id = 0;
    {
      Use insert(w.insert_trial);
      insert->bind(1, run_id);
      insert->bind(2, trial.number);
      insert->bind(3, base::hash_hex(params_hash(trial.params)));
      bind_optional(*insert, 4, trial.objective);
      bind_optional(*insert, 5, trial.standard_error);
      insert->bind(6, std::string(to_string(trial.status)));
      if (trial.failure_reason.empty()) {
        insert->bind(7);
      } else {
        insert->bindNoCopy(7, trial.failure_reason);
      }
      insert->bind(8, static_cast<std::int64_t>(trial.matches.size()));
      insert->bind(9, trial.wall_seconds);
      insert->exec();
      trial_id = w.database.getLastInsertRowid();
    }
    for (const TrialParam& param : trial.params) {
      Use insert(w.insert_param);
      insert->bind(1, trial_id);
      insert->bindNoCopy(2, param.situation);
      insert->bindNoCopy(3, param.goal);
      insert->bind(4, param.value);
      insert->exec();
    }
    // a failed trial's matches are its own too, but it has no block row: no objective
    w.add_matches({.trial_id = trial_id}, trial.matches);
    if (trial.status == TrialStatus::kOk) {
      Use insert(w.insert_own_block);
      insert->bind(1, trial_id);
      insert->bindNoCopy(2, trial.terms_json);
      insert->exec();
    }
    transaction.commit();
    return trial_id;
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, w.file, "recording " + place.record());
  }
}

void Writer::record_block(std::int64_t trial_id, const BlockRecord& block) {
  Impl& w = *impl_;
  const Impl::StoredTrial trial = w.stored_trial(trial_id);
  const std::string name = block_name(block.kind, block.block);
  const Place place(w.file, name + " of " + trial.label);
  if (trial.status != TrialStatus::kOk) {
    place.fail("trial_id", std::to_string(trial_id), "the trial failed; only an ok trial plays further blocks");
  }
  check_block(place, block);
  const std::string kind(to_string(block.kind));
  try {
    SQLite::Transaction transaction(w.database, SQLite::TransactionBehavior::IMMEDIATE);
    {
      Use query(w.has_block);
      query->bind(1, trial_id);
      query->bind(2, kind);
      query->bind(3, block.block);
      if (query->executeStep()) {
        place.fail("block", std::to_string(block.block), "the trial has its " + name + " already");
      }
    }
    {
      Use insert(w.insert_block);
      insert->bind(1, trial_id);
      insert->bind(2, kind);
      insert->bind(3, block.block);
      insert->bind(4, block.objective);
      bind_optional(*insert, 5, block.standard_error);
      insert->bindNoCopy(6, block.terms_json);
      insert->bind(7, static_cast<std::int64_t>(block.matches.size()));
      insert->bind(8, block.wall_seconds);
      insert->exec();
    }
    w.add_matches({.trial_id = trial_id, .kind = block.kind, .block = block.block}, block.matches);
    transaction.commit();
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, w.file, "recording " + place.record());
  }
}

void Writer::set_chosen_trial(std::int64_t run_id, std::int64_t trial_id) {
  Impl& w = *impl_;
  const std::string run = w.run_label(run_id);
  const Place place(w.file, "the chosen trial of " + run);
  try {
    SQLite::Transaction transaction(w.database, SQLite::TransactionBehavior::IMMEDIATE);
    {
      const std::optional<Impl::StoredTrial> trial = w.find_stored_trial(trial_id);
      if (!trial || trial->run_id != run_id) place.fail("trial_id", std::to_string(trial_id), "not a trial of " + run);
      if (trial->status != TrialStatus::kOk) {
        place.fail("trial_id", std::to_string(trial_id),
                   trial->label + " failed; the best of a run is a trial with an objective");
      }
    }
    Use update(w.set_chosen);
    update->bind(1, run_id);
    update->bind(2, trial_id);
    update->exec();
    transaction.commit();
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, w.file, "setting " + place.record());
  }
}

std::int64_t Writer::record_event(std::int64_t run_id, std::string_view kind, std::string_view detail_json) {
  Impl& w = *impl_;
  const Place place(w.file, "event of " + w.run_label(run_id));
  const std::string kind_text(kind);
  const std::string detail(detail_json);
  place.text("kind", kind_text);
  place.json("detail_json", detail);
  try {
    Use insert(w.insert_event);
    insert->bind(1, run_id);
    insert->bind(2, kind_text);
    insert->bind(3, detail);
    insert->exec();
    return w.database.getLastInsertRowid();
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, w.file, "recording the " + place.record());
  }
}

std::int64_t Writer::record_validation(std::int64_t run_id, const ValidationRecord& validation) {
  Impl& w = *impl_;
  const std::string run = w.run_label(run_id);
  const Place place(w.file, "validation '" + validation.label + "' of " + run);
  place.text("label", validation.label);
  if (!validation.trial_id && validation.weights_json.empty()) {
    place.fail("the validated weights are needed: a trial_id or weights_json");
  }
  if (!validation.weights_json.empty()) place.json("weights_json", validation.weights_json);
  place.finite("objective", validation.objective);
  if (validation.standard_error) place.non_negative("standard_error", *validation.standard_error);
  place.non_negative("wall_seconds", validation.wall_seconds);
  if (validation.matches.empty()) place.fail("matches", "[]", "a validation needs at least one match");
  for (std::size_t i = 0; i < validation.matches.size(); ++i) check_match(place, i, validation.matches[i]);
  try {
    SQLite::Transaction transaction(w.database, SQLite::TransactionBehavior::IMMEDIATE);
    if (validation.trial_id) {
      Use owner(w.trial_run);
      owner->bind(1, *validation.trial_id);
      if (!owner->executeStep() || owner->getColumn(0).getInt64() != run_id) {
        place.fail("trial_id", std::to_string(*validation.trial_id), "not a trial of " + run);
      }
    }
    std::int64_t validation_id = 0;
    {
      Use insert(w.insert_validation);
      insert->bind(1, run_id);
      insert->bind(2, validation.label);
      if (validation.trial_id) {
        insert->bind(3, *validation.trial_id);
      } else {
        insert->bind(3);
      }
      if (validation.weights_json.empty()) {
        insert->bind(4);
      } else {
        insert->bind(4, validation.weights_json);
      }
      insert->bind(5, validation.objective);
      bind_optional(*insert, 6, validation.standard_error);
      insert->bind(7, static_cast<std::int64_t>(validation.matches.size()));
      insert->bind(8, validation.wall_seconds);
      insert->exec();
      validation_id = w.database.getLastInsertRowid();
    }
    w.add_matches({.validation_id = validation_id}, validation.matches);
    transaction.commit();
    return validation_id;
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, w.file, "recording " + place.record());
  }
}

LearningRunHandle Writer::create_or_find_learning_run(const LearningRunSpec& spec) {
  Impl& w = *impl_;
  const RunTable table{w.database, "learning_runs.status", w.find_learning_run, w.insert_learning_run,
                       w.count_train_episodes};
  const FoundRun run = create_or_find(
      w.file, table, {"learning run", spec.name, spec.algorithm, spec.seed, spec.config_json, spec.git_commit, nullptr});
  return {.id = run.id, .name = spec.name, .status = run.status, .train_episodes = run.stored, .created = run.created};
}

void Writer::set_learning_run_status(std::int64_t learning_run_id, RunStatus status) {
  Impl& w = *impl_;
  const std::string run = w.learning_run_label(learning_run_id);
  try {
    Use update(w.set_learning_status);
    update->bind(1, learning_run_id);
    update->bind(2, std::string(to_string(status)));
    update->exec();
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, w.file, "setting the status of " + run);
  }
}

void Writer::record_learning_episodes(std::int64_t learning_run_id, std::span<const LearningEpisode> episodes) {
  Impl& w = *impl_;
  const Place place(w.file, "episodes of " + w.learning_run_label(learning_run_id));
  for (std::size_t i = 0; i < episodes.size(); ++i) check_episode(place, i, episodes[i]);
  try {
    SQLite::Transaction transaction(w.database, SQLite::TransactionBehavior::IMMEDIATE);
    for (const LearningEpisode& episode : episodes) {
      Use insert(w.insert_episode);
      insert->bind(1, learning_run_id);
      insert->bindNoCopy(2, to_string(episode.phase).data());
      insert->bind(3, episode.number);
      insert->bind(4, episode.trained_episodes);
      insert->bind(5, static_cast<std::int64_t>(episode.seed));
      insert->bind(6, episode.noise);
      insert->bind(7, episode.total_reward);
      insert->bind(8, episode.success ? 1 : 0);
      insert->bind(9, episode.steps);
      bind_optional(*insert, 10, episode.time_to_kick);
      insert->bindNoCopy(11, episode.stats_json);
      insert->exec();
    }
    transaction.commit();
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, w.file, "recording the " + place.record());
  }
}

}  // namespace teamtune::db
