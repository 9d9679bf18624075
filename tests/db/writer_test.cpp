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
