// The writer: what it stores, what it refuses (naming the field), and that a refused or
// failed call stores nothing.
#include <SQLiteCpp/Database.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <stdexcept>

#include "base/text.h"
#include "db/reader.h"
#include "db/writer.h"
#include "tests/db/sample_records.h"
#include "tests/db/temp_dir.h"

namespace teamtune::db {
namespace {

using testing::TempDir;

template <typename Call>
std::string refusal(Call call) {
  try {
    call();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

class WriterTest : public ::testing::Test {
 protected:
  int count(const std::string& table) {
    SQLite::Database raw(file_.string(), SQLite::OPEN_READONLY);
    return raw.execAndGet("SELECT count(*) FROM " + table).getInt();
  }

  TempDir dir_;
  std::filesystem::path file_ = dir_ / "t.db";
  Writer writer_{file_};
};

TEST_F(WriterTest, ATrialIsStoredWithEverythingItCarries) {
  const RunHandle run = writer_.create_or_find_run(sample::run("night", 6));
  EXPECT_TRUE(run.created);
  EXPECT_EQ(run.trial_count, 0);
  const TrialRecord record = sample::trial(1, 6);
  const std::int64_t trial_id = writer_.record_trial(run.id, record);

  const auto stored = Reader(file_).trial(trial_id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->run_name, "night");
  EXPECT_EQ(stored->summary.number, 1);
  EXPECT_EQ(stored->summary.objective, record.objective);  // bit for bit
  EXPECT_EQ(stored->summary.standard_error, record.standard_error);
  EXPECT_EQ(stored->summary.status, TrialStatus::kOk);
  EXPECT_EQ(stored->summary.match_count, 6);
  EXPECT_EQ(stored->summary.params_hash, params_hash(record.params));
  EXPECT_EQ(stored->summary.wall_seconds, record.wall_seconds);
  EXPECT_TRUE(std::regex_match(stored->summary.finished_at,
                               std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)")))
      << stored->summary.finished_at;
  ASSERT_EQ(stored->params.size(), record.params.size());
  for (const TrialParam& param : record.params) {
    const auto found = std::find_if(stored->params.begin(), stored->params.end(), [&](const TrialParam& p) {
      return p.situation == param.situation && p.goal == param.goal;
    });
    ASSERT_NE(found, stored->params.end());
    EXPECT_EQ(found->value, param.value);
  }
  EXPECT_TRUE(std::is_sorted(stored->params.begin(), stored->params.end(), [](const auto& a, const auto& b) {
    return std::tie(a.situation, a.goal) < std::tie(b.situation, b.goal);
  }));
  ASSERT_EQ(stored->matches.size(), record.matches.size());
  int wins = 0;
  for (std::size_t i = 0; i < record.matches.size(); ++i) {
    const MatchRow& want = record.matches[i];
    const MatchRow& seen = stored->matches[i];
    EXPECT_EQ(seen.seed, want.seed);
    EXPECT_EQ(seen.opponent, want.opponent);
    EXPECT_EQ(seen.side, want.side);
    EXPECT_EQ(seen.goals_for, want.goals_for);
    EXPECT_EQ(seen.goals_against, want.goals_against);
    EXPECT_EQ(seen.state_hash, want.state_hash);
    EXPECT_EQ(seen.stats_json, want.stats_json);
    EXPECT_EQ(seen.wall_seconds, want.wall_seconds);
    wins += want.goals_for > want.goals_against ? 1 : 0;
  }
  EXPECT_EQ(stored->summary.wins, wins);
}

TEST_F(WriterTest, ExtremeValuesSurviveExactly) {
  const RunHandle run = writer_.create_or_find_run(sample::run("edges", 1));
  TrialRecord record = sample::trial(1, 1);
  record.params[0].value = -0.0;
  record.params[1].value = std::numeric_limits<double>::denorm_min();
  record.params[2].value = 1e308;
  record.matches[0].seed = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  record.matches[0].state_hash = ~std::uint64_t{0};
  record.matches[0].opponent = "l'équipe \"quoted\", with commas";
  const std::int64_t id = writer_.record_trial(run.id, record);
  const auto stored = Reader(file_).trial(id);
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->summary.params_hash, params_hash(record.params));
  EXPECT_EQ(stored->matches[0].seed, record.matches[0].seed);
  EXPECT_EQ(stored->matches[0].state_hash, record.matches[0].state_hash);
  EXPECT_EQ(stored->matches[0].opponent, record.matches[0].opponent);
  // SQLite keeps every double but the sign of zero; the hash agrees with what is stored
  EXPECT_EQ(params_hash(stored->params), stored->summary.params_hash);
  for (const TrialParam& param : stored->params) {
    const auto original = std::find_if(record.params.begin(), record.params.end(), [&](const TrialParam& p) {
      return p.situation == param.situation && p.goal == param.goal;
    });
    EXPECT_EQ(std::bit_cast<std::uint64_t>(param.value), std::bit_cast<std::uint64_t>(original->value + 0.0));
  }
}

TEST_F(WriterTest, CreateOrFindRunResumesARunWithTheSameConfig) {
  const RunHandle first = writer_.create_or_find_run(sample::run("resume", 2));
  for (int number = 1; number <= 3; ++number) writer_.record_trial(first.id, sample::trial(number, 2));
  writer_.set_run_status(first.id, RunStatus::kInterrupted);
  RunSpec again = sample::run("resume", 2);
  // the same JSON value written differently is the same config
  const nlohmann::json config = nlohmann::json::parse(again.config_json);
  again.config_json = config.dump(4);
  const RunHandle second = writer_.create_or_find_run(again);
  EXPECT_FALSE(second.created);
  EXPECT_EQ(second.id, first.id);
  EXPECT_EQ(second.trial_count, 3);
  EXPECT_EQ(second.status, RunStatus::kInterrupted);
}

TEST_F(WriterTest, ARunNameWithAnotherConfigIsRefusedNamingTheDifference) {
  writer_.create_or_find_run(sample::run("taken", 2));
  RunSpec other = sample::run("taken", 2);
  auto config = nlohmann::json::parse(other.config_json);
  config["match"]["referee"]["half_seconds"] = 30;
  other.config_json = config.dump();
  const std::string message = refusal([&] { writer_.create_or_find_run(other); });
  EXPECT_NE(message.find(file_.string() + ": run 'taken': config_json: differs at /match/referee/half_seconds: "
                                          "stored 60, given 30; a different run needs a new name"),
            std::string::npos)
      << message;
  other = sample::run("taken", 2);
  other.algorithm = "LN_BOBYQA";
  EXPECT_NE(refusal([&] { writer_.create_or_find_run(other); })
                .find("algorithm = \"LN_BOBYQA\": the stored run has \"LN_SBPLX\""),
            std::string::npos);
  other = sample::run("taken", 2);
  other.seeds.push_back(5);
  EXPECT_NE(refusal([&] { writer_.create_or_find_run(other); }).find("seeds = [1000,5]"), std::string::npos);
  EXPECT_EQ(count("runs"), 1);
}

TEST_F(WriterTest, TrialNumbersRunFromOneWithoutGaps) {
  const RunHandle run = writer_.create_or_find_run(sample::run("numbers", 2));
  EXPECT_NE(refusal([&] { writer_.record_trial(run.id, sample::trial(2, 2)); })
                .find("trial 2 of run 'numbers': number = 2: the run has 0 trials, the next is 1"),
            std::string::npos);
  writer_.record_trial(run.id, sample::trial(1, 2));
  EXPECT_NE(refusal([&] { writer_.record_trial(run.id, sample::trial(1, 2)); }).find("the next is 2"),
            std::string::npos);
  EXPECT_NE(refusal([&] { writer_.record_trial(run.id, sample::trial(3, 2)); }).find("the next is 2"),
            std::string::npos);
  writer_.record_trial(run.id, sample::trial(2, 2));
  EXPECT_EQ(count("trials"), 2);
  // numbers are per run
  const RunHandle other = writer_.create_or_find_run(sample::run("other", 2));
  writer_.record_trial(other.id, sample::trial(1, 2));
  EXPECT_NE(refusal([&] { writer_.record_trial(999, sample::trial(1, 2)); }).find(file_.string() + ": run_id = 999: no such run"),
            std::string::npos);
}

TEST_F(WriterTest, BadTrialInputIsRefusedNamingTheFieldAndStoresNothing) {
  const RunHandle run = writer_.create_or_find_run(sample::run("bad", 3));
  struct Case {
    const char* expected;
    void (*spoil)(TrialRecord&);
  };
  const Case cases[] = {
      {"objective = none: an ok trial needs an objective", [](TrialRecord& t) { t.objective.reset(); }},
      {"objective = nan: must be a finite number", [](TrialRecord& t) { t.objective = std::nan(""); }},
      {"standard_error = -1: must be a finite number >= 0", [](TrialRecord& t) { t.standard_error = -1; }},
      {"wall_seconds = inf", [](TrialRecord& t) { t.wall_seconds = INFINITY; }},
      {"params = []: a trial stores the weights it played with", [](TrialRecord& t) { t.params.clear(); }},
      {"params[2].value = nan", [](TrialRecord& t) { t.params[2].value = NAN; }},
      {"params[1].goal = \"\": must not be empty", [](TrialRecord& t) { t.params[1].goal.clear(); }},
      {"params = \"attack_ours/possession\": the same (situation, goal) twice",
       [](TrialRecord& t) { t.params.push_back({"attack_ours", "possession", 0.5}); }},
      {"matches = []: an ok trial needs at least one match", [](TrialRecord& t) { t.matches.clear(); }},
      {"matches[2].stats_json = \"{\\\"kicks\\\": 3\": not valid JSON",
       [](TrialRecord& t) { t.matches[2].stats_json = "{\"kicks\": 3"; }},
      {"matches[0].seed = 9223372036854775808: must be < 2^63",
       [](TrialRecord& t) { t.matches[0].seed = std::uint64_t{1} << 63; }},
      {"matches[1].goals_against = -1: must be >= 0", [](TrialRecord& t) { t.matches[1].goals_against = -1; }},
      {"matches[1].opponent = \"\": must not be empty", [](TrialRecord& t) { t.matches[1].opponent.clear(); }},
      {"failure_reason = \"oops\": only a failed trial has one", [](TrialRecord& t) { t.failure_reason = "oops"; }},
      {"objective = 0.3333333333333333: a failed trial has no objective",
       [](TrialRecord& t) {
         t.status = TrialStatus::kFailed;
         t.failure_reason = "crash";
         t.objective = 1.0 / 3;
       }},
      {"failure_reason = \"\": must not be empty",
       [](TrialRecord& t) {
         t.status = TrialStatus::kFailed;
         t.objective.reset();
       }},
  };
  for (const Case& c : cases) {
    TrialRecord trial = sample::trial(1, 3);
    c.spoil(trial);
    const std::string message = refusal([&] { writer_.record_trial(run.id, trial); });
    EXPECT_EQ(message.rfind(file_.string() + ": trial 1 of run 'bad': ", 0), 0U) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << "expected " << c.expected << "\n got " << message;
  }
  EXPECT_EQ(count("trials"), 0);
  EXPECT_EQ(count("trial_params"), 0);
  EXPECT_EQ(count("matches"), 0);
  // and the writer is as good as new
  writer_.record_trial(run.id, sample::trial(1, 3));
  EXPECT_EQ(count("matches"), 3);
}

TEST_F(WriterTest, AFailedTrialIsStoredWithItsReasonAndTheMatchesItPlayed) {
  const RunHandle run = writer_.create_or_find_run(sample::run("fails", 4));
  TrialRecord trial = sample::trial(1, 4);
  trial.status = TrialStatus::kFailed;
  trial.objective.reset();
  trial.standard_error.reset();
  trial.failure_reason = "worker 3 exited with signal 11";
  trial.matches.resize(2);
  const auto stored = Reader(file_).trial(writer_.record_trial(run.id, trial));
  ASSERT_TRUE(stored);
  EXPECT_EQ(stored->summary.status, TrialStatus::kFailed);
  EXPECT_FALSE(stored->summary.objective);
  EXPECT_EQ(stored->summary.failure_reason, "worker 3 exited with signal 11");
  EXPECT_EQ(stored->matches.size(), 2U);
}

TEST_F(WriterTest, ATrialThatFailsHalfwayLeavesNothingBehind) {
  const RunHandle run = writer_.create_or_find_run(sample::run("atomic", 8));
  writer_.record_trial(run.id, sample::trial(1, 8));
  {
    // make SQLite itself fail at the fifth match of the next trial, inside the transaction
    SQLite::Database raw(file_.string(), SQLite::OPEN_READWRITE);
    raw.exec(
        "CREATE TRIGGER fail_fifth BEFORE INSERT ON matches WHEN NEW.position = 5 AND NEW.trial_id > 1 "
        "BEGIN SELECT RAISE(ABORT, 'disk on fire'); END");
  }
  try {
    writer_.record_trial(run.id, sample::trial(2, 8));
    ADD_FAILURE() << "the trigger did not fire";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find("recording trial 2 of run 'atomic'"), std::string::npos) << error.what();
  }
  EXPECT_EQ(count("trials"), 1);
  EXPECT_EQ(count("trial_params"), 12);
  EXPECT_EQ(count("matches"), 8);
  {
    SQLite::Database raw(file_.string(), SQLite::OPEN_READWRITE);
    raw.exec("DROP TRIGGER fail_fifth");
  }
  writer_.record_trial(run.id, sample::trial(2, 8));
  EXPECT_EQ(count("matches"), 16);
  EXPECT_TRUE(Reader(file_).check().ok());
}

TEST_F(WriterTest, EventsAndStatusTellTheRunsStory) {
  const RunHandle run = writer_.create_or_find_run(sample::run("story", 2));
  writer_.record_event(run.id, "started", R"({"workers": 4})");
  writer_.set_run_status(run.id, RunStatus::kInterrupted);
  writer_.record_event(run.id, "interrupted", R"({"signal": "SIGINT"})");
  {
    const auto stored = Reader(file_).find_run("story");
    ASSERT_TRUE(stored);
    EXPECT_EQ(stored->status, RunStatus::kInterrupted);
    EXPECT_TRUE(stored->ended_at);
  }
  writer_.set_run_status(run.id, RunStatus::kRunning);
  writer_.record_event(run.id, "resumed");
  EXPECT_FALSE(Reader(file_).find_run("story")->ended_at);
  writer_.set_run_status(run.id, RunStatus::kFinished);
  const auto events = Reader(file_).events(run.id);
  ASSERT_EQ(events.size(), 3U);
  EXPECT_EQ(events[0].kind, "started");
  EXPECT_EQ(events[0].detail_json, R"({"workers": 4})");
  EXPECT_EQ(events[2].kind, "resumed");
  EXPECT_EQ(events[2].detail_json, "{}");
  EXPECT_NE(refusal([&] { writer_.record_event(run.id, "note", "{oops"); }).find("detail_json = \"{oops\": not valid JSON"),
            std::string::npos);
  EXPECT_NE(refusal([&] { writer_.record_event(run.id, ""); }).find("kind = \"\": must not be empty"), std::string::npos);
}

TEST_F(WriterTest, ValidationsKeepTheirMatchesAndTheirWeights) {
  const RunHandle run = writer_.create_or_find_run(sample::run("valid", 2));
  const std::int64_t best = writer_.record_trial(run.id, sample::trial(1, 2));
  ValidationRecord validation;
  validation.label = "best";
  validation.trial_id = best;
  validation.objective = 0.5;
  validation.standard_error = 0.1;
  validation.wall_seconds = 3;
  for (int position = 1; position <= 4; ++position) validation.matches.push_back(sample::match(500, position));
  writer_.record_validation(run.id, validation);
  ValidationRecord fallback = validation;
  fallback.label = "default";
  fallback.trial_id.reset();
  EXPECT_NE(refusal([&] { writer_.record_validation(run.id, fallback); }).find("a trial_id or weights_json"),
            std::string::npos);
  fallback.weights_json = R"({"attack_ours": {"possession": 1}})";
  writer_.record_validation(run.id, fallback);

  const RunHandle other = writer_.create_or_find_run(sample::run("elsewhere", 2));
  EXPECT_NE(refusal([&] { writer_.record_validation(other.id, validation); })
                .find("trial_id = " + std::to_string(best) + ": not a trial of run 'elsewhere'"),
            std::string::npos);

  const auto stored = Reader(file_).validations(run.id);
  ASSERT_EQ(stored.size(), 2U);
  EXPECT_EQ(stored[0].label, "best");
  EXPECT_EQ(stored[0].trial_id, best);
  EXPECT_EQ(stored[0].matches.size(), 4U);
  EXPECT_EQ(stored[0].matches[3].state_hash, sample::match(500, 4).state_hash);
  EXPECT_EQ(stored[1].weights_json, fallback.weights_json);
  EXPECT_EQ(count("matches"), 2 + 8);
  EXPECT_TRUE(Reader(file_).check().ok());
}

// The matches of two lists are the same, field by field.
void expect_same_matches(const std::vector<MatchRow>& seen, const std::vector<MatchRow>& want,
                         const std::string& what) {
  ASSERT_EQ(seen.size(), want.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(seen[i].seed, want[i].seed) << what << " match " << i + 1;
    EXPECT_EQ(seen[i].opponent, want[i].opponent) << what << " match " << i + 1;
    EXPECT_EQ(seen[i].side, want[i].side) << what << " match " << i + 1;
    EXPECT_EQ(seen[i].goals_for, want[i].goals_for) << what << " match " << i + 1;
    EXPECT_EQ(seen[i].goals_against, want[i].goals_against) << what << " match " << i + 1;
    EXPECT_EQ(seen[i].state_hash, want[i].state_hash) << what << " match " << i + 1;
    EXPECT_EQ(seen[i].stats_json, want[i].stats_json) << what << " match " << i + 1;
    EXPECT_EQ(seen[i].wall_seconds, want[i].wall_seconds) << what << " match " << i + 1;
  }
}

TEST_F(WriterTest, AnOkTrialIsItsOwnTrainingBlockZeroAFailedTrialHasNoBlock) {
  const RunHandle run = writer_.create_or_find_run(sample::run("own", 4));
  TrialRecord record = sample::trial(1, 4);
  record.terms_json = R"({"goal_difference": 0.25, "possession": 0.5})";
  const std::int64_t ok = writer_.record_trial(run.id, record);
  TrialRecord failed = sample::trial(2, 4);
  failed.status = TrialStatus::kFailed;
  failed.objective.reset();
  failed.standard_error.reset();
  failed.failure_reason = "worker 1 hung";
  failed.matches.resize(2);
  failed.terms_json = R"({"possession": 0.5})";  // checked, not stored: a failed trial has no block
  const std::int64_t failed_id = writer_.record_trial(run.id, failed);

  const Reader reader(file_);
  const auto trial = reader.trial(ok);
  const auto blocks = reader.blocks(ok, true);
  ASSERT_EQ(blocks.size(), 1U);
  EXPECT_EQ(blocks[0].kind, BlockKind::kTraining);
  EXPECT_EQ(blocks[0].block, 0);
  EXPECT_EQ(blocks[0].objective, *record.objective);
  EXPECT_EQ(blocks[0].standard_error, record.standard_error);
  EXPECT_EQ(blocks[0].terms_json, record.terms_json);
  EXPECT_EQ(blocks[0].match_count, 4);
  EXPECT_EQ(blocks[0].wall_seconds, record.wall_seconds);
  EXPECT_EQ(blocks[0].finished_at, trial->summary.finished_at);
  expect_same_matches(blocks[0].matches, record.matches, "training block 0");
  EXPECT_TRUE(reader.blocks(ok, false)[0].matches.empty());
  EXPECT_EQ(trial->summary.training_blocks, 1);
  EXPECT_EQ(trial->summary.final_blocks, 0);

  EXPECT_TRUE(reader.blocks(failed_id, true).empty());
  EXPECT_EQ(reader.trial(failed_id)->summary.training_blocks, 0);
  EXPECT_EQ(reader.trial(failed_id)->matches.size(), 2U);
  EXPECT_TRUE(reader.blocks(12345).empty());
  EXPECT_EQ(count("trial_blocks"), 1);
  EXPECT_TRUE(reader.check().ok());

  TrialRecord bad = sample::trial(3, 4);
  bad.terms_json = "[1, 2]";
  EXPECT_NE(refusal([&] { writer_.record_trial(run.id, bad); }).find("terms_json = \"[1, 2]\": must be a JSON object"),
            std::string::npos);
  bad.terms_json = "{";
  EXPECT_NE(refusal([&] { writer_.record_trial(run.id, bad); }).find("terms_json = \"{\": not valid JSON"),
            std::string::npos);
  EXPECT_EQ(count("trials"), 2);
}

TEST_F(WriterTest, BlocksAreStoredWithTheirMatchesAndReadTrainingFirstEachByNumber) {
  const RunHandle run = writer_.create_or_find_run(sample::run("race", 4));
  const TrialRecord record = sample::trial(1, 4);
  const std::int64_t trial_id = writer_.record_trial(run.id, record);
  // recorded out of order: readers order by kind, then number, never by insertion
  const std::vector<BlockRecord> recorded{
      sample::block(1, BlockKind::kFinal, 1, 3), sample::block(1, BlockKind::kTraining, 2, 4),
      sample::block(1, BlockKind::kFinal, 0, 3), sample::block(1, BlockKind::kTraining, 1, 4),
      sample::block(1, BlockKind::kTraining, 10, 1)};
  for (const BlockRecord& block : recorded) writer_.record_block(trial_id, block);

  const Reader reader(file_);
  const auto blocks = reader.blocks(trial_id, true);
  std::vector<std::string> order;
  for (const StoredBlock& block : blocks) {
    order.push_back(std::string(to_string(block.kind)) + " " + std::to_string(block.block));
  }
  EXPECT_EQ(order, (std::vector<std::string>{"training 0", "training 1", "training 2", "training 10", "final 0",
                                             "final 1"}));
  for (const StoredBlock& block : blocks) {
    if (block.kind == BlockKind::kTraining && block.block == 0) continue;
    const int match_count = block.kind == BlockKind::kFinal ? 3 : block.block == 10 ? 1 : 4;
    const BlockRecord want = sample::block(1, block.kind, block.block, match_count);
    const std::string what = std::string(to_string(block.kind)) + " block " + std::to_string(block.block);
    EXPECT_EQ(block.objective, want.objective) << what;
    EXPECT_EQ(block.standard_error, want.standard_error) << what;
    EXPECT_EQ(block.terms_json, want.terms_json) << what;
    EXPECT_EQ(block.match_count, static_cast<int>(want.matches.size())) << what;
    EXPECT_EQ(block.wall_seconds, want.wall_seconds) << what;
    EXPECT_FALSE(block.finished_at.empty()) << what;
    expect_same_matches(block.matches, want.matches, what);
  }
  EXPECT_FALSE(blocks[3].standard_error);  // a block of one match has none

  // the trial itself stays what training block 0 was: its matches, counts and outcomes
  const auto trial = reader.trial(trial_id);
  expect_same_matches(trial->matches, record.matches, "the trial's own matches");
  EXPECT_EQ(trial->summary.match_count, 4);
  EXPECT_EQ(trial->summary.objective, record.objective);
  int wins = 0;
  int goals_for = 0;
  for (const MatchRow& match : record.matches) {
    wins += match.goals_for > match.goals_against ? 1 : 0;
    goals_for += match.goals_for;
  }
  EXPECT_EQ(trial->summary.wins, wins);
  EXPECT_EQ(trial->summary.goals_for, goals_for);
  EXPECT_EQ(trial->summary.wins + trial->summary.draws + trial->summary.losses, 4);
  EXPECT_EQ(trial->summary.training_blocks, 4);
  EXPECT_EQ(trial->summary.final_blocks, 2);
  const auto listed = reader.trials(run.id);
  ASSERT_EQ(listed.size(), 1U);
  EXPECT_EQ(listed[0].training_blocks, 4);
  EXPECT_EQ(listed[0].final_blocks, 2);
  EXPECT_EQ(listed[0].wins, wins);

  // and so does the view
  SQLite::Database raw(file_.string(), SQLite::OPEN_READONLY);
  SQLite::Statement stats(raw, "SELECT matches, wins, goals_for, training_blocks, final_blocks FROM trial_match_stats "
                               "WHERE trial_id = ?");
  stats.bind(1, trial_id);
  ASSERT_TRUE(stats.executeStep());
  EXPECT_EQ(stats.getColumn(0).getInt(), 4);
  EXPECT_EQ(stats.getColumn(1).getInt(), wins);
  EXPECT_EQ(stats.getColumn(2).getInt(), goals_for);
  EXPECT_EQ(stats.getColumn(3).getInt(), 4);
  EXPECT_EQ(stats.getColumn(4).getInt(), 2);
  EXPECT_EQ(count("matches"), 4 + 3 + 4 + 3 + 4 + 1);
  EXPECT_TRUE(reader.check().ok());
}

TEST_F(WriterTest, BadBlocksAreRefusedNamingTheFieldAndStoreNothing) {
  const RunHandle run = writer_.create_or_find_run(sample::run("strict", 3));
  const std::int64_t trial_id = writer_.record_trial(run.id, sample::trial(1, 3));
  TrialRecord failed = sample::trial(2, 3);
  failed.status = TrialStatus::kFailed;
  failed.objective.reset();
  failed.failure_reason = "crash";
  const std::int64_t failed_id = writer_.record_trial(run.id, failed);
  writer_.record_block(trial_id, sample::block(1, BlockKind::kFinal, 0, 3));
  const int blocks_before = count("trial_blocks");
  const int matches_before = count("matches");

  const std::string prefix = file_.string() + ": final block 1 of trial 1 of run 'strict': ";
  struct Case {
    const char* expected;
    void (*spoil)(BlockRecord&);
  };
  const Case cases[] = {
      {"objective = nan: must be a finite number", [](BlockRecord& b) { b.objective = std::nan(""); }},
      {"objective = inf: must be a finite number", [](BlockRecord& b) { b.objective = INFINITY; }},
      {"standard_error = -0.5: must be a finite number >= 0", [](BlockRecord& b) { b.standard_error = -0.5; }},
      {"wall_seconds = -1: must be a finite number >= 0", [](BlockRecord& b) { b.wall_seconds = -1; }},
      {"terms_json = \"{\\\"a\\\": \": not valid JSON", [](BlockRecord& b) { b.terms_json = "{\"a\": "; }},
      {"terms_json = \"[3]\": must be a JSON object", [](BlockRecord& b) { b.terms_json = "[3]"; }},
      {"matches = []: a block needs at least one match", [](BlockRecord& b) { b.matches.clear(); }},
      {"matches[1].seed = 9223372036854775808: must be < 2^63",
       [](BlockRecord& b) { b.matches[1].seed = std::uint64_t{1} << 63; }},
      {"matches[2].stats_json = \"nope\": not valid JSON", [](BlockRecord& b) { b.matches[2].stats_json = "nope"; }},
      {"matches[0].goals_for = -2: must be >= 0", [](BlockRecord& b) { b.matches[0].goals_for = -2; }},
  };
  for (const Case& c : cases) {
    BlockRecord block = sample::block(1, BlockKind::kFinal, 1, 3);
    c.spoil(block);
    const std::string message = refusal([&] { writer_.record_block(trial_id, block); });
    EXPECT_EQ(message.rfind(prefix, 0), 0U) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << "expected " << c.expected << "\n got " << message;
  }
  // the block's identity
  EXPECT_EQ(refusal([&] { writer_.record_block(trial_id, sample::block(1, BlockKind::kFinal, 0, 3)); }),
            file_.string() + ": final block 0 of trial 1 of run 'strict': block = 0: the trial has its final block 0 "
                             "already");
  EXPECT_EQ(refusal([&] { writer_.record_block(trial_id, sample::block(1, BlockKind::kTraining, 0, 3)); }),
            file_.string() + ": training block 0 of trial 1 of run 'strict': block = 0: training block 0 is the "
                             "trial's own evaluation, stored by record_trial");
  BlockRecord negative = sample::block(1, BlockKind::kTraining, 1, 3);
  negative.block = -1;
  EXPECT_EQ(refusal([&] { writer_.record_block(trial_id, negative); }),
            file_.string() + ": training block -1 of trial 1 of run 'strict': block = -1: must be >= 0");
  // the trial's
  EXPECT_EQ(refusal([&] { writer_.record_block(999, sample::block(1, BlockKind::kFinal, 1, 3)); }),
            file_.string() + ": trial_id = 999: no such trial");
  EXPECT_EQ(refusal([&] { writer_.record_block(failed_id, sample::block(2, BlockKind::kFinal, 0, 3)); }),
            file_.string() + ": final block 0 of trial 2 of run 'strict': trial_id = " + std::to_string(failed_id) +
                ": the trial failed; only an ok trial plays further blocks");

  EXPECT_EQ(count("trial_blocks"), blocks_before);
  EXPECT_EQ(count("matches"), matches_before);
  // and the writer is as good as new
  writer_.record_block(trial_id, sample::block(1, BlockKind::kFinal, 1, 3));
  EXPECT_EQ(count("matches"), matches_before + 3);
  EXPECT_TRUE(Reader(file_).check().ok());
}

TEST_F(WriterTest, ABlockThatFailsHalfwayLeavesNothingBehind) {
  const RunHandle run = writer_.create_or_find_run(sample::run("half", 6));
  const std::int64_t trial_id = writer_.record_trial(run.id, sample::trial(1, 6));
  {
    SQLite::Database raw(file_.string(), SQLite::OPEN_READWRITE);
    raw.exec(
        "CREATE TRIGGER fail_fourth BEFORE INSERT ON matches WHEN NEW.block_kind = 'final' AND NEW.position = 4 "
        "BEGIN SELECT RAISE(ABORT, 'disk on fire'); END");
  }
  try {
    writer_.record_block(trial_id, sample::block(1, BlockKind::kFinal, 0, 6));
    ADD_FAILURE() << "the trigger did not fire";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find("recording final block 0 of trial 1 of run 'half'"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(count("trial_blocks"), 1);
  EXPECT_EQ(count("matches"), 6);
  {
    SQLite::Database raw(file_.string(), SQLite::OPEN_READWRITE);
    raw.exec("DROP TRIGGER fail_fourth");
  }
  writer_.record_block(trial_id, sample::block(1, BlockKind::kFinal, 0, 6));
  EXPECT_EQ(Reader(file_).blocks(trial_id, true).back().matches.size(), 6U);
  EXPECT_TRUE(Reader(file_).check().ok());
}

TEST_F(WriterTest, TheChosenTrialIsTheRunsBestInTheViewsAndTheReaders) {
  const RunHandle run = writer_.create_or_find_run(sample::run("raced", 2));
  std::vector<std::int64_t> ids;
  for (const double objective : {0.5, 2.0, 1.0}) {
    TrialRecord trial = sample::trial(static_cast<int>(ids.size()) + 1, 2);
    trial.objective = objective;
    ids.push_back(writer_.record_trial(run.id, trial));
  }
  TrialRecord failed = sample::trial(4, 2);
  failed.status = TrialStatus::kFailed;
  failed.objective.reset();
  failed.failure_reason = "crash";
  const std::int64_t failed_id = writer_.record_trial(run.id, failed);
  const RunHandle other = writer_.create_or_find_run(sample::run("other", 2));
  const std::int64_t other_trial = writer_.record_trial(other.id, sample::trial(1, 2));

  // before the race: the highest objective
  {
    const auto found = Reader(file_).find_run("raced");
    EXPECT_EQ(found->best_trial_id, ids[1]);
    EXPECT_FALSE(found->chosen);
  }
  // the race chose trial 3, not the highest objective
  writer_.set_chosen_trial(run.id, ids[2]);
  const auto expect_best = [&](std::int64_t trial_id, int number, double objective) {
    const Reader reader(file_);
    const auto found = reader.find_run("raced");
    ASSERT_TRUE(found);
    EXPECT_EQ(found->best_trial_id, trial_id);
    EXPECT_EQ(found->best_number, number);
    EXPECT_EQ(found->best_objective, objective);
    EXPECT_TRUE(found->chosen);
    const auto runs = reader.runs();
    ASSERT_EQ(runs.size(), 2U);
    EXPECT_EQ(runs[0].best_trial_id, trial_id);
    EXPECT_TRUE(runs[0].chosen);
    EXPECT_EQ(runs[1].best_trial_id, other_trial);  // the other run keeps its highest objective
    EXPECT_FALSE(runs[1].chosen);
    EXPECT_EQ(reader.run_detail(run.id)->summary.best_trial_id, trial_id);
    SQLite::Database raw(file_.string(), SQLite::OPEN_READONLY);
    EXPECT_EQ(raw.execAndGet("SELECT trial_id || '/' || number || '/' || chosen FROM best_trial_per_run "
                             "WHERE run_name = 'raced'")
                  .getString(),
              std::to_string(trial_id) + "/" + std::to_string(number) + "/1");
    EXPECT_EQ(raw.execAndGet("SELECT best_trial_id || '/' || best_number || '/' || chosen FROM run_overview "
                             "WHERE name = 'raced'")
                  .getString(),
              std::to_string(trial_id) + "/" + std::to_string(number) + "/1");
    EXPECT_EQ(raw.execAndGet("SELECT chosen FROM run_overview WHERE name = 'other'").getInt(), 0);
    EXPECT_EQ(raw.execAndGet("SELECT chosen FROM best_trial_per_run WHERE run_name = 'other'").getInt(), 0);
  };
  expect_best(ids[2], 3, 1.0);
  // a choice even below the earlier best of the run, and a second choice replaces the first
  writer_.set_chosen_trial(run.id, ids[0]);
  expect_best(ids[0], 1, 0.5);

  const std::string prefix = file_.string() + ": the chosen trial of run 'raced': ";
  EXPECT_EQ(refusal([&] { writer_.set_chosen_trial(run.id, other_trial); }),
            prefix + "trial_id = " + std::to_string(other_trial) + ": not a trial of run 'raced'");
  EXPECT_EQ(refusal([&] { writer_.set_chosen_trial(run.id, 999); }),
            prefix + "trial_id = 999: not a trial of run 'raced'");
  EXPECT_EQ(refusal([&] { writer_.set_chosen_trial(run.id, failed_id); }),
            prefix + "trial_id = " + std::to_string(failed_id) +
                ": trial 4 of run 'raced' failed; the best of a run is a trial with an objective");
  EXPECT_EQ(refusal([&] { writer_.set_chosen_trial(999, ids[0]); }), file_.string() + ": run_id = 999: no such run");
  expect_best(ids[0], 1, 0.5);  // refusals change nothing
  EXPECT_TRUE(Reader(file_).check().ok());
}

TEST_F(WriterTest, LearningEpisodesAreStoredInBatches) {
  LearningRunSpec spec;
  spec.name = "approach";
  spec.algorithm = "reinforce-gng";
  spec.seed = 3;
  spec.config_json = R"({"episodes": 4})";
  const LearningRunHandle run = writer_.create_or_find_learning_run(spec);
  EXPECT_TRUE(run.created);
  std::vector<LearningEpisode> episodes(4);
  for (int i = 0; i < 4; ++i) {
    episodes[static_cast<std::size_t>(i)].number = i + 1;
    episodes[static_cast<std::size_t>(i)].trained_episodes = i;
    episodes[static_cast<std::size_t>(i)].success = i >= 2;
    episodes[static_cast<std::size_t>(i)].total_reward = i * 0.25;
    if (i >= 2) episodes[static_cast<std::size_t>(i)].time_to_kick = 1.5;
  }
  writer_.record_learning_episodes(run.id, episodes);
  LearningEpisode held_out = episodes[0];
  held_out.phase = EpisodePhase::kEval;
  held_out.success = true;
  writer_.record_learning_episodes(run.id, std::span(&held_out, 1));
  // a duplicate in a batch stores none of the batch
  std::vector<LearningEpisode> again{episodes[3], episodes[0]};
  again[0].number = 5;
  EXPECT_NE(refusal([&] { writer_.record_learning_episodes(run.id, again); }).find("UNIQUE constraint failed"),
            std::string::npos);
  EXPECT_EQ(count("learning_episodes"), 5);

  const LearningRunHandle resumed = writer_.create_or_find_learning_run(spec);
  EXPECT_FALSE(resumed.created);
  EXPECT_EQ(resumed.train_episodes, 4);
  writer_.set_learning_run_status(run.id, RunStatus::kFinished);

  const Reader reader(file_);
  const auto runs = reader.learning_runs();
  ASSERT_EQ(runs.size(), 1U);
  EXPECT_EQ(runs[0].train_episodes, 4);
  EXPECT_EQ(runs[0].eval_episodes, 1);
  EXPECT_EQ(runs[0].eval_success_rate, 1.0);
  EXPECT_EQ(runs[0].status, RunStatus::kFinished);
  const auto stored = reader.learning_episodes(run.id);
  ASSERT_EQ(stored.size(), 5U);
  EXPECT_EQ(stored[0].phase, EpisodePhase::kTrain);
  EXPECT_EQ(stored[3].time_to_kick, 1.5);
  EXPECT_FALSE(stored[0].time_to_kick);
  EXPECT_EQ(stored[4].phase, EpisodePhase::kEval);
}

TEST_F(WriterTest, ALearningRunNameWithAnotherSpecIsRefusedNamingTheDifference) {
  LearningRunSpec spec;
  spec.name = "taken";
  spec.algorithm = "reinforce-gng";
  spec.seed = 3;
  spec.config_json = R"({"task": {"noise": 0}, "episodes": 4})";
  writer_.create_or_find_learning_run(spec);
  const std::string prefix = file_.string() + ": learning run 'taken': ";
  const std::string advice = "; a different learning run needs a new name";
  LearningRunSpec other = spec;
  other.algorithm = "reinforce";
  EXPECT_EQ(refusal([&] { writer_.create_or_find_learning_run(other); }),
            prefix + "algorithm = \"reinforce\": the stored run has \"reinforce-gng\"" + advice);
  other = spec;
  other.seed = 4;
  EXPECT_EQ(refusal([&] { writer_.create_or_find_learning_run(other); }),
            prefix + "seed = 4: the stored run has 3" + advice);
  other = spec;
  other.config_json = R"({"task": {"noise": 1}, "episodes": 4})";
  EXPECT_EQ(refusal([&] { writer_.create_or_find_learning_run(other); }),
            prefix + "config_json: differs at /task/noise: stored 0, given 1" + advice);
  other = spec;
  other.config_json = "{oops";
  EXPECT_EQ(refusal([&] { writer_.create_or_find_learning_run(other); }),
            prefix + "config_json = \"{oops\": not valid JSON");
  other = spec;
  other.seed = std::uint64_t{1} << 63;
  EXPECT_EQ(refusal([&] { writer_.create_or_find_learning_run(other); }),
            prefix + "seed = 9223372036854775808: must be < 2^63 (SQLite integers are signed)");
  EXPECT_EQ(count("learning_runs"), 1);
  EXPECT_EQ(refusal([&] { writer_.set_learning_run_status(999, RunStatus::kFailed); }),
            file_.string() + ": learning_run_id = 999: no such learning run");
}

TEST(ParamsHashTest, IsOrderFreeAndBitExact) {
  std::vector<TrialParam> params{{"a", "x", 0.5}, {"b", "y", 0.25}};
  const std::uint64_t hash = params_hash(params);
  std::vector<TrialParam> swapped{params[1], params[0]};
  EXPECT_EQ(params_hash(swapped), hash);
  params[0].value = std::nextafter(0.5, 1.0);
  EXPECT_NE(params_hash(params), hash);
  EXPECT_EQ(params_hash(std::vector<TrialParam>{{"a", "x", 0.0}}), params_hash(std::vector<TrialParam>{{"a", "x", -0.0}}));
  // the names are separated: ("ab", "c") is not ("a", "bc")
  EXPECT_NE(params_hash(std::vector<TrialParam>{{"ab", "c", 1}}), params_hash(std::vector<TrialParam>{{"a", "bc", 1}}));
  // the derivation is part of the stored format (docs/SCHEMA.md): pinned
  EXPECT_EQ(base::hash_hex(params_hash(std::vector<TrialParam>{{"attack_ours", "possession", 0.5}})), "7f0ad155f7c51381");
}

}  // namespace
}  // namespace teamtune::db
