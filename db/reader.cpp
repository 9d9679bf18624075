#include "db/reader.h"

#include <SQLiteCpp/Statement.h>
#include <algorithm>
#include <charconv>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>

#include "base/field_error.h"
#include "base/files.h"
#include "base/text.h"
#include "db/connection.h"
#include "db/statement_use.h"

namespace teamtune::db {
namespace {

namespace fs = std::filesystem;
using detail::Use;

// One read transaction: the statements inside it see the same committed state, even
// while the writer commits more trials (WAL snapshot isolation).
class Snapshot {
 public:
  explicit Snapshot(SQLite::Database& database) : database_(database) { database_.exec("BEGIN"); }
  ~Snapshot() {
    try {
      database_.exec("COMMIT");
    } catch (const SQLite::Exception&) {
      // a read transaction has nothing to lose; the connection ends it on the next BEGIN
    }
  }
  Snapshot(const Snapshot&) = delete;
  Snapshot& operator=(const Snapshot&) = delete;

 private:
  SQLite::Database& database_;
};

std::optional<double> optional_double(const SQLite::Column& column) {
  if (column.isNull()) return std::nullopt;
  return column.getDouble();
}

std::optional<std::int64_t> optional_int64(const SQLite::Column& column) {
  if (column.isNull()) return std::nullopt;
  return column.getInt64();
}

std::optional<std::string> optional_text(const SQLite::Column& column) {
  if (column.isNull()) return std::nullopt;
  return column.getString();
}

std::string text_or_empty(const SQLite::Column& column) { return column.isNull() ? "" : column.getString(); }

// The trial columns of a TrialSummary; `rest` picks and orders the trials. The match
// outcomes come from match_outcomes per trial: a GROUP BY over a join would sort every
// match of the run in a temporary B-tree, where a seek per trial reads only the covering
// index matches_goals_by_trial. The block counts are seeks into trial_blocks' key.
std::string trial_sql(const std::string& rest) {
  return "SELECT trial_id, run_id, number, params_hash, objective, standard_error, status, failure_reason, "
         "match_count, wall_seconds, finished_at, "
         "(SELECT count(*) FROM trial_blocks AS b WHERE b.trial_id = trials.trial_id AND b.kind = 'training'), "
         "(SELECT count(*) FROM trial_blocks AS b WHERE b.trial_id = trials.trial_id AND b.kind = 'final') "
         "FROM trials " +
         rest;
}

// Of the trial's own matches only (training block 0): what its objective was computed on.
constexpr const char* kMatchOutcomes =
    "SELECT coalesce(sum(goals_for > goals_against), 0), coalesce(sum(goals_for = goals_against), 0), "
    "coalesce(sum(goals_for < goals_against), 0), coalesce(sum(goals_for), 0), coalesce(sum(goals_against), 0) "
    "FROM matches WHERE trial_id = ? AND block_kind = 'training' AND block = 0";

constexpr const char* kRunColumns =
    "SELECT run_id, name, algorithm, seed, status, git_commit, started_at, ended_at, trials, failed_trials, "
    "last_trial_at, best_trial_id, best_number, best_objective, best_standard_error, chosen FROM run_overview ";

constexpr const char* kMatchColumns =
    "SELECT seed, opponent, side, goals_for, goals_against, state_hash, stats_json, wall_seconds FROM matches ";

// Training blocks first, each kind by number.
constexpr const char* kBlocks =
    "SELECT kind, block, objective, standard_error, terms_json, match_count, wall_seconds, finished_at "
    "FROM trial_blocks WHERE trial_id = ? ORDER BY kind = 'final', block";

// Blocks whose stored matches disagree with their row: rows counting other than what is
// stored, and matches of a block without a row (except a failed trial's own matches,
// which have none by design). Training blocks first, as blocks() orders them.
constexpr const char* kIncompleteBlocks =
    "SELECT trial_id, kind, block, stored, match_count FROM ("
    " SELECT b.trial_id, b.kind, b.block, b.match_count, (SELECT count(*) FROM matches AS m"
    "  WHERE m.trial_id = b.trial_id AND m.block_kind = b.kind AND m.block = b.block) AS stored"
    " FROM trial_blocks AS b"
    " UNION ALL"
    " SELECT m.trial_id, m.block_kind, m.block, NULL, count(*) FROM matches AS m"
    " JOIN trials AS t ON t.trial_id = m.trial_id"
    " WHERE NOT (t.status = 'failed' AND m.block_kind = 'training' AND m.block = 0)"
    "  AND NOT EXISTS (SELECT 1 FROM trial_blocks AS b"
    "   WHERE b.trial_id = m.trial_id AND b.kind = m.block_kind AND b.block = m.block)"
    " GROUP BY m.trial_id, m.block_kind, m.block) "
    "WHERE match_count IS NULL OR stored <> match_count ORDER BY trial_id, kind = 'final', block";

RunSummary run_summary(SQLite::Statement& row) {
  RunSummary run;
  run.id = row.getColumn(0).getInt64();
  run.name = row.getColumn(1).getString();
  run.algorithm = row.getColumn(2).getString();
  run.seed = static_cast<std::uint64_t>(row.getColumn(3).getInt64());
  run.status = parse_run_status(row.getColumn(4).getString(), "runs.status");
  run.git_commit = row.getColumn(5).getString();
  run.started_at = row.getColumn(6).getString();
  run.ended_at = optional_text(row.getColumn(7));
  run.trial_count = row.getColumn(8).getInt();
  run.failed_count = row.getColumn(9).getInt();
  run.last_trial_at = optional_text(row.getColumn(10));
  run.best_trial_id = optional_int64(row.getColumn(11));
  if (const auto number = optional_int64(row.getColumn(12))) run.best_number = static_cast<int>(*number);
  run.best_objective = optional_double(row.getColumn(13));
  run.best_standard_error = optional_double(row.getColumn(14));
  run.chosen = row.getColumn(15).getInt() != 0;
  return run;
}

TrialSummary trial_summary(SQLite::Statement& row) {
  TrialSummary trial;
  trial.id = row.getColumn(0).getInt64();
  trial.run_id = row.getColumn(1).getInt64();
  trial.number = row.getColumn(2).getInt();
  trial.params_hash = base::parse_hash_hex(row.getColumn(3).getString(), "trials.params_hash");
  trial.objective = optional_double(row.getColumn(4));
  trial.standard_error = optional_double(row.getColumn(5));
  trial.status = parse_trial_status(row.getColumn(6).getString(), "trials.status");
  trial.failure_reason = text_or_empty(row.getColumn(7));
  trial.match_count = row.getColumn(8).getInt();
  trial.wall_seconds = row.getColumn(9).getDouble();
  trial.finished_at = row.getColumn(10).getString();
  trial.training_blocks = row.getColumn(11).getInt();
  trial.final_blocks = row.getColumn(12).getInt();
  return trial;
}

MatchRow match_row(SQLite::Statement& row) {
  MatchRow match;
  match.seed = static_cast<std::uint64_t>(row.getColumn(0).getInt64());
  match.opponent = row.getColumn(1).getString();
  match.side = parse_side(row.getColumn(2).getString(), "matches.side");
  match.goals_for = row.getColumn(3).getInt();
  match.goals_against = row.getColumn(4).getInt();
  match.state_hash = base::parse_hash_hex(row.getColumn(5).getString(), "matches.state_hash");
  match.stats_json = row.getColumn(6).getString();
  match.wall_seconds = row.getColumn(7).getDouble();
  return match;
}

}  // namespace

struct Reader::Impl {
  explicit Impl(const fs::path& path)
      : file(path),
        database(detail::open_database(path, detail::OpenMode::kRead)),
        runs(database, std::string(kRunColumns) + "ORDER BY run_id"),
        run_by_name(database, std::string(kRunColumns) + "WHERE name = ?"),
        run_by_id(database, std::string(kRunColumns) + "WHERE run_id = ?"),
        run_config(database, "SELECT config_json, seeds_json FROM runs WHERE run_id = ?"),
        trials_by_objective(database, trial_sql("WHERE run_id = ?1 ORDER BY objective DESC, number LIMIT ?2")),
        trials_by_number(database, trial_sql("WHERE run_id = ?1 ORDER BY number LIMIT ?2")),
        trial_by_id(database, trial_sql("WHERE trial_id = ?1")),
        match_outcomes(database, kMatchOutcomes),
        trial_id_by_number(database, "SELECT trial_id FROM trials WHERE run_id = ? AND number = ?"),
        run_name(database, "SELECT name FROM runs WHERE run_id = ?"),
        params(database, "SELECT situation, goal, value FROM trial_params WHERE trial_id = ? ORDER BY situation, goal"),
        trial_matches(database, std::string(kMatchColumns) +
                                    "WHERE trial_id = ? AND block_kind = 'training' AND block = 0 ORDER BY position"),
        blocks(database, kBlocks),
        block_matches(database, std::string(kMatchColumns) +
                                    "WHERE trial_id = ?1 AND block_kind = ?2 AND block = ?3 ORDER BY position"),
        validation_matches(database, std::string(kMatchColumns) + "WHERE validation_id = ? ORDER BY position"),
        best_so_far(database,
                    "SELECT number, objective, standard_error, best_objective FROM best_so_far WHERE run_id = ? "
                    "ORDER BY number"),
        events(database, "SELECT event_id, kind, at, detail_json FROM events WHERE run_id = ? ORDER BY event_id"),
        activity_totals(database,
                        "SELECT (SELECT count(*) FROM trials WHERE run_id = ?1), "
                        // from the block rows (a failed trial has none: its own row), not the matches
                        "(SELECT total(b.match_count) FROM trial_blocks AS b JOIN trials AS t USING (trial_id) "
                        "WHERE t.run_id = ?1) + "
                        "(SELECT total(match_count) FROM trials WHERE run_id = ?1 AND objective IS NULL), "
                        "(SELECT total(b.wall_seconds) FROM trial_blocks AS b JOIN trials AS t USING (trial_id) "
                        "WHERE t.run_id = ?1) + "
                        "(SELECT total(wall_seconds) FROM trials WHERE run_id = ?1 AND objective IS NULL)"),
        activity_latest(database,
                        "SELECT number, finished_at FROM trials WHERE run_id = ? "
                        "ORDER BY number DESC LIMIT ?"),
        session_start(database,
                       "SELECT at FROM events WHERE run_id = ? AND kind IN ('started', 'resumed') "
                       "ORDER BY event_id DESC LIMIT 1"),
        validations(database,
                    "SELECT validation_id, label, trial_id, weights_json, objective, standard_error, wall_seconds, "
                    "finished_at FROM validations WHERE run_id = ? ORDER BY validation_id"),
        learning_runs(database,
                      "SELECT l.learning_run_id, l.name, l.algorithm, l.seed, l.status, l.started_at, l.ended_at, "
                      "(SELECT count(*) FROM learning_episodes AS e WHERE e.learning_run_id = l.learning_run_id "
                      "AND e.phase = 'train'), "
                      "(SELECT count(*) FROM learning_episodes AS e WHERE e.learning_run_id = l.learning_run_id "
                      "AND e.phase = 'eval'), "
                      "(SELECT avg(e.success) FROM learning_episodes AS e WHERE e.learning_run_id = "
                      "l.learning_run_id AND e.phase = 'eval') "
                      "FROM learning_runs AS l ORDER BY l.learning_run_id"),
        learning_episodes(database,
                          "SELECT phase, number, trained_episodes, seed, noise, total_reward, success, steps, "
                          "time_to_kick, stats_json FROM learning_episodes WHERE learning_run_id = ? "
                          "ORDER BY phase DESC, number") {}

  // wins, draws, losses and goals of a trial read from its matches
  void add_outcomes(TrialSummary& trial) {
    Use query(match_outcomes);
    query->bind(1, trial.id);
    query->executeStep();
    trial.wins = query->getColumn(0).getInt();
    trial.draws = query->getColumn(1).getInt();
    trial.losses = query->getColumn(2).getInt();
    trial.goals_for = query->getColumn(3).getInt();
    trial.goals_against = query->getColumn(4).getInt();
  }

  std::optional<TrialDetail> load_trial(std::int64_t trial_id) {
    TrialDetail detail;
    {
      Use query(trial_by_id);
      query->bind(1, trial_id);
      if (!query->executeStep()) return std::nullopt;
      detail.summary = trial_summary(trial_by_id);
    }
    add_outcomes(detail.summary);
    {
      Use query(run_name);
      query->bind(1, detail.summary.run_id);
      query->executeStep();
      detail.run_name = query->getColumn(0).getString();
    }
    detail.params = load_params(trial_id);
    detail.matches = load_matches(trial_matches, trial_id);
    return detail;
  }

  std::vector<TrialParam> load_params(std::int64_t trial_id) {
    std::vector<TrialParam> rows;
    Use query(params);
    query->bind(1, trial_id);
    while (query->executeStep()) {
      rows.push_back({query->getColumn(0).getString(), query->getColumn(1).getString(), query->getColumn(2).getDouble()});
    }
    return rows;
  }

  std::vector<MatchRow> load_matches(SQLite::Statement& statement, std::int64_t owner_id) {
    std::vector<MatchRow> rows;
    Use query(statement);
    query->bind(1, owner_id);
    while (query->executeStep()) rows.push_back(match_row(statement));
    return rows;
  }

  std::vector<MatchRow> load_block_matches(std::int64_t trial_id, BlockKind kind, int block) {
    std::vector<MatchRow> rows;
    Use query(block_matches);
    query->bind(1, trial_id);
    query->bind(2, std::string(to_string(kind)));
    query->bind(3, block);
    while (query->executeStep()) rows.push_back(match_row(block_matches));
    return rows;
  }

  // Runs `body`, turning a SQLite failure into an exception naming the file.
  template <typename Body>
  auto guarded(const std::string& what, Body body) {
    try {
      return body();
    } catch (const SQLite::Exception& error) {
      detail::rethrow_sqlite_error(error, file, what);
    }
  }

  fs::path file;
  // declared before the statements: they must be finalised before the connection closes
  SQLite::Database database;
  SQLite::Statement runs;
  SQLite::Statement run_by_name;
  SQLite::Statement run_by_id;
  SQLite::Statement run_config;
  SQLite::Statement trials_by_objective;
  SQLite::Statement trials_by_number;
  SQLite::Statement trial_by_id;
  SQLite::Statement match_outcomes;
  SQLite::Statement trial_id_by_number;
  SQLite::Statement run_name;
  SQLite::Statement params;
  SQLite::Statement trial_matches;
  SQLite::Statement blocks;
  SQLite::Statement block_matches;
  SQLite::Statement validation_matches;
  SQLite::Statement best_so_far;
  SQLite::Statement events;
  SQLite::Statement activity_totals;
  SQLite::Statement activity_latest;
  SQLite::Statement session_start;
  SQLite::Statement validations;
  SQLite::Statement learning_runs;
  SQLite::Statement learning_episodes;
};

Reader::Reader(const fs::path& file) {
  try {
    impl_ = std::make_unique<Impl>(file);
  } catch (const SQLite::Exception& error) {
    detail::rethrow_sqlite_error(error, file, "preparing the reader's statements");
  }
}

Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

const fs::path& Reader::file() const { return impl_->file; }

std::vector<RunSummary> Reader::runs() const {
  Impl& r = *impl_;
  return r.guarded("listing the runs", [&r] {
    std::vector<RunSummary> rows;
    Use query(r.runs);
    while (query->executeStep()) rows.push_back(run_summary(r.runs));
    return rows;
  });
}

std::optional<RunSummary> Reader::find_run(std::string_view name_or_id) const {
  Impl& r = *impl_;
  const std::string text(name_or_id);
  return r.guarded("finding run '" + text + "'", [&r, &text]() -> std::optional<RunSummary> {
    {
      Use query(r.run_by_name);
      query->bind(1, text);
      if (query->executeStep()) return run_summary(r.run_by_name);
    }
    std::int64_t id = 0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), id);
    if (error != std::errc() || end != text.data() + text.size()) return std::nullopt;
    Use query(r.run_by_id);
    query->bind(1, id);
    if (query->executeStep()) return run_summary(r.run_by_id);
    return std::nullopt;
  });
}

RunSummary Reader::existing_run(std::string_view name_or_id) const {
  std::optional<RunSummary> run = find_run(name_or_id);
  if (!run) {
    throw std::invalid_argument(file().string() + ": no run named or numbered '" + std::string(name_or_id) + "'");
  }
  return std::move(*run);
}

std::optional<RunDetail> Reader::run_detail(std::int64_t run_id) const {
  Impl& r = *impl_;
  return r.guarded("reading run " + std::to_string(run_id), [&r, run_id]() -> std::optional<RunDetail> {
    Snapshot snapshot(r.database);
    RunDetail detail;
    {
      Use query(r.run_by_id);
      query->bind(1, run_id);
      if (!query->executeStep()) return std::nullopt;
      detail.summary = run_summary(r.run_by_id);
    }
    Use query(r.run_config);
    query->bind(1, run_id);
    query->executeStep();
    detail.config_json = query->getColumn(0).getString();
    const std::string source = r.file.string() + ": run " + std::to_string(run_id) + ": runs.seeds_json";
    const nlohmann::json seeds = base::parse_json_text(query->getColumn(1).getString(), source);
    try {
      detail.seeds = seeds.get<std::vector<std::uint64_t>>();
    } catch (const nlohmann::json::exception&) {
      throw base::field_error(source, "", base::shown_json(seeds), "must be an array of seeds");
    }
    return detail;
  });
}

std::vector<TrialSummary> Reader::trials(std::int64_t run_id, TrialOrder order, std::optional<int> limit) const {
  Impl& r = *impl_;
  if (limit && *limit < 1) {
    throw base::field_error(r.file.string(), "limit", std::to_string(*limit), "must be >= 1");
  }
  return r.guarded("listing the trials of run " + std::to_string(run_id), [&r, run_id, order, limit] {
    SQLite::Statement& statement = order == TrialOrder::kObjective ? r.trials_by_objective : r.trials_by_number;
    Snapshot snapshot(r.database);
    std::vector<TrialSummary> rows;
    {
      Use query(statement);
      query->bind(1, run_id);
      query->bind(2, limit ? *limit : -1);  // LIMIT -1: no limit
      while (query->executeStep()) rows.push_back(trial_summary(statement));
    }
    for (TrialSummary& trial : rows) r.add_outcomes(trial);
    return rows;
  });
}

std::optional<TrialDetail> Reader::trial(std::int64_t trial_id) const {
  Impl& r = *impl_;
  return r.guarded("reading trial " + std::to_string(trial_id), [&r, trial_id] {
    Snapshot snapshot(r.database);
    return r.load_trial(trial_id);
  });
}

std::optional<TrialDetail> Reader::trial_by_number(std::int64_t run_id, int number) const {
  Impl& r = *impl_;
  const std::string what = "reading trial " + std::to_string(number) + " of run " + std::to_string(run_id);
  return r.guarded(what, [&r, run_id, number]() -> std::optional<TrialDetail> {
    Snapshot snapshot(r.database);
    std::int64_t trial_id = 0;
    {
      Use query(r.trial_id_by_number);
      query->bind(1, run_id);
      query->bind(2, number);
      if (!query->executeStep()) return std::nullopt;
      trial_id = query->getColumn(0).getInt64();
    }
    return r.load_trial(trial_id);
  });
}

std::vector<TrialParam> Reader::weights(std::int64_t trial_id) const {
  Impl& r = *impl_;
  return r.guarded("reading the weights of trial " + std::to_string(trial_id),
                   [&r, trial_id] { return r.load_params(trial_id); });
}

std::optional<std::string> Reader::run_version(std::int64_t run_id) const {
  Impl& r = *impl_;
  return r.guarded("reading the version of run " + std::to_string(run_id), [&r, run_id]() -> std::optional<std::string> {
    // rows are only ever added, and a run's row changes in status, end, choice and config:
    // the counts and largest ids of what is added, and the row, tell every change
    SQLite::Statement query(
        r.database,
        "SELECT r.name || char(31) || r.started_at || char(31) || r.status || char(31) || coalesce(r.ended_at, '') || "
        "char(31) || coalesce(r.chosen_trial_id, 0) || char(31) || r.git_commit || char(31) || r.config_json || char(31) || "
        "(SELECT count(*) || '/' || coalesce(max(trial_id), 0) FROM trials WHERE run_id = r.run_id) || char(31) || "
        "(SELECT count(*) FROM trial_blocks b JOIN trials t ON t.trial_id = b.trial_id WHERE t.run_id = r.run_id) || "
        "char(31) || (SELECT coalesce(max(event_id), 0) FROM events WHERE run_id = r.run_id) || char(31) || "
        "(SELECT count(*) || '/' || coalesce(max(validation_id), 0) FROM validations WHERE run_id = r.run_id) "
        "FROM runs r WHERE r.run_id = ?");
    query.bind(1, run_id);
    if (!query.executeStep()) return std::nullopt;
    return query.getColumn(0).getString();
  });
}

void Reader::visit_run_weights(std::int64_t run_id, const WeightVisitor& visit) const {
  Impl& r = *impl_;
  r.guarded("reading the weights of run " + std::to_string(run_id), [&r, run_id, &visit] {
    // prepared here, not with the others: one call per report
    SQLite::Statement query(r.database,
                            "SELECT p.trial_id, p.situation, p.goal, p.value FROM trials t "
                            "JOIN trial_params p ON p.trial_id = t.trial_id WHERE t.run_id = ?");
    query.bind(1, run_id);
    while (query.executeStep()) {
      const SQLite::Column situation = query.getColumn(1);
      const SQLite::Column goal = query.getColumn(2);
      visit(query.getColumn(0).getInt64(),
            std::string_view(situation.getText(), static_cast<std::size_t>(situation.getBytes())),
            std::string_view(goal.getText(), static_cast<std::size_t>(goal.getBytes())), query.getColumn(3).getDouble());
    }
  });
}

std::vector<StoredBlock> Reader::blocks(std::int64_t trial_id, bool with_matches) const {
  Impl& r = *impl_;
  return r.guarded("reading the blocks of trial " + std::to_string(trial_id), [&r, trial_id, with_matches] {
    Snapshot snapshot(r.database);
    std::vector<StoredBlock> rows;
    {
      Use query(r.blocks);
      query->bind(1, trial_id);
      while (query->executeStep()) {
        StoredBlock block;
        block.kind = parse_block_kind(query->getColumn(0).getString(), "trial_blocks.kind");
        block.block = query->getColumn(1).getInt();
        block.objective = query->getColumn(2).getDouble();
        block.standard_error = optional_double(query->getColumn(3));
        block.terms_json = query->getColumn(4).getString();
        block.match_count = query->getColumn(5).getInt();
        block.wall_seconds = query->getColumn(6).getDouble();
        block.finished_at = query->getColumn(7).getString();
        rows.push_back(std::move(block));
      }
    }
    if (with_matches) {
      for (StoredBlock& block : rows) block.matches = r.load_block_matches(trial_id, block.kind, block.block);
    }
    return rows;
  });
}

std::vector<BestSoFarPoint> Reader::best_so_far(std::int64_t run_id) const {
  Impl& r = *impl_;
  return r.guarded("reading the best-so-far curve of run " + std::to_string(run_id), [&r, run_id] {
    std::vector<BestSoFarPoint> points;
    Use query(r.best_so_far);
    query->bind(1, run_id);
    while (query->executeStep()) {
      points.push_back({query->getColumn(0).getInt(), optional_double(query->getColumn(1)),
                        optional_double(query->getColumn(2)), optional_double(query->getColumn(3))});
    }
    return points;
  });
}

RunActivity Reader::activity(std::int64_t run_id) const {
  Impl& r = *impl_;
  return r.guarded("reading the activity of run " + std::to_string(run_id), [&r, run_id] {
    Snapshot snapshot(r.database);
    RunActivity activity;
    {
      Use query(r.activity_totals);
      query->bind(1, run_id);
      query->executeStep();
      activity.trials = query->getColumn(0).getInt();
      activity.matches = static_cast<std::int64_t>(query->getColumn(1).getDouble());
      activity.trial_seconds = query->getColumn(2).getDouble();
    }
    {
      Use query(r.activity_latest);
      query->bind(1, run_id);
      query->bind(2, RunActivity::kLatestTrials);
      while (query->executeStep()) {
        activity.latest.push_back({query->getColumn(0).getInt(), query->getColumn(1).getString()});
      }
      std::reverse(activity.latest.begin(), activity.latest.end());
    }
    Use query(r.session_start);
    query->bind(1, run_id);
    if (query->executeStep()) activity.session_start = query->getColumn(0).getString();
    return activity;
  });
}

std::vector<StoredEvent> Reader::events(std::int64_t run_id) const {
  Impl& r = *impl_;
  return r.guarded("reading the events of run " + std::to_string(run_id), [&r, run_id] {
    std::vector<StoredEvent> rows;
    Use query(r.events);
    query->bind(1, run_id);
    while (query->executeStep()) {
      rows.push_back({query->getColumn(0).getInt64(), query->getColumn(1).getString(), query->getColumn(2).getString(),
                      query->getColumn(3).getString()});
    }
    return rows;
  });
}

std::vector<StoredValidation> Reader::validations(std::int64_t run_id) const {
  Impl& r = *impl_;
  return r.guarded("reading the validations of run " + std::to_string(run_id), [&r, run_id] {
    Snapshot snapshot(r.database);
    std::vector<StoredValidation> rows;
    {
      Use query(r.validations);
      query->bind(1, run_id);
      while (query->executeStep()) {
        StoredValidation validation;
        validation.id = query->getColumn(0).getInt64();
        validation.label = query->getColumn(1).getString();
        validation.trial_id = optional_int64(query->getColumn(2));
        validation.weights_json = text_or_empty(query->getColumn(3));
        validation.objective = query->getColumn(4).getDouble();
        validation.standard_error = optional_double(query->getColumn(5));
        validation.wall_seconds = query->getColumn(6).getDouble();
        validation.finished_at = query->getColumn(7).getString();
        rows.push_back(std::move(validation));
      }
    }
    for (StoredValidation& validation : rows) validation.matches = r.load_matches(r.validation_matches, validation.id);
    return rows;
  });
}

std::vector<LearningRunSummary> Reader::learning_runs() const {
  Impl& r = *impl_;
  return r.guarded("listing the learning runs", [&r] {
    std::vector<LearningRunSummary> rows;
    Use query(r.learning_runs);
    while (query->executeStep()) {
      LearningRunSummary run;
      run.id = query->getColumn(0).getInt64();
      run.name = query->getColumn(1).getString();
      run.algorithm = query->getColumn(2).getString();
      run.seed = static_cast<std::uint64_t>(query->getColumn(3).getInt64());
      run.status = parse_run_status(query->getColumn(4).getString(), "learning_runs.status");
      run.started_at = query->getColumn(5).getString();
      run.ended_at = optional_text(query->getColumn(6));
      run.train_episodes = query->getColumn(7).getInt();
      run.eval_episodes = query->getColumn(8).getInt();
      run.eval_success_rate = optional_double(query->getColumn(9));
      rows.push_back(std::move(run));
    }
    return rows;
  });
}

std::vector<LearningEpisode> Reader::learning_episodes(std::int64_t learning_run_id) const {
  Impl& r = *impl_;
  return r.guarded("reading the episodes of learning run " + std::to_string(learning_run_id), [&r, learning_run_id] {
    std::vector<LearningEpisode> rows;
    Use query(r.learning_episodes);
    query->bind(1, learning_run_id);
    while (query->executeStep()) {
      LearningEpisode episode;
      episode.phase = parse_episode_phase(query->getColumn(0).getString(), "learning_episodes.phase");
      episode.number = query->getColumn(1).getInt();
      episode.trained_episodes = query->getColumn(2).getInt();
      episode.seed = static_cast<std::uint64_t>(query->getColumn(3).getInt64());
      episode.noise = query->getColumn(4).getDouble();
      episode.total_reward = query->getColumn(5).getDouble();
      episode.success = query->getColumn(6).getInt() != 0;
      episode.steps = query->getColumn(7).getInt();
      episode.time_to_kick = optional_double(query->getColumn(8));
      episode.stats_json = query->getColumn(9).getString();
      rows.push_back(std::move(episode));
    }
    return rows;
  });
}

CheckReport Reader::check() const {
  Impl& r = *impl_;
  return r.guarded("checking the database", [&r] {
    Snapshot snapshot(r.database);
    CheckReport report;
    {
      SQLite::Statement integrity(r.database, "PRAGMA integrity_check");
      while (integrity.executeStep()) {
        const std::string line = integrity.getColumn(0).getString();
        if (line != "ok") report.integrity_errors.push_back(line);
      }
    }
    {
      SQLite::Statement foreign_keys(r.database, "PRAGMA foreign_key_check");
      while (foreign_keys.executeStep()) ++report.foreign_key_violations;
    }
    {
      SQLite::Statement incomplete(r.database,
                                   "SELECT trial_id FROM trials AS t WHERE match_count <> "
                                   "(SELECT count(*) FROM matches AS m WHERE m.trial_id = t.trial_id "
                                   "AND m.block_kind = 'training' AND m.block = 0) ORDER BY trial_id");
      while (incomplete.executeStep()) report.incomplete_trials.push_back(incomplete.getColumn(0).getInt64());
    }
    {
      SQLite::Statement incomplete(r.database, kIncompleteBlocks);
      while (incomplete.executeStep()) {
        IncompleteBlock block;
        block.trial_id = incomplete.getColumn(0).getInt64();
        block.kind = parse_block_kind(incomplete.getColumn(1).getString(), "matches.block_kind");
        block.block = incomplete.getColumn(2).getInt();
        block.stored_matches = incomplete.getColumn(3).getInt();
        if (const auto count = optional_int64(incomplete.getColumn(4))) block.match_count = static_cast<int>(*count);
        report.incomplete_blocks.push_back(block);
      }
    }
    {
      SQLite::Statement incomplete(r.database,
                                   "SELECT validation_id FROM validations AS v WHERE match_count <> "
                                   "(SELECT count(*) FROM matches AS m WHERE m.validation_id = v.validation_id) "
                                   "ORDER BY validation_id");
      while (incomplete.executeStep()) report.incomplete_validations.push_back(incomplete.getColumn(0).getInt64());
    }
    return report;
  });
}

}  // namespace teamtune::db
