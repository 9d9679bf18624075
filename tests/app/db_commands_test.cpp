// teamtune runs and teamtune trials against a real database: the three formats, the
// orders, one trial with its blocks and matches, a run whose best a race chose, and
// one-line errors with exit 2 that leave files as they were (damaged stored JSON too).
#include <SQLiteCpp/Database.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/text.h"
#include "db/reader.h"
#include "db/writer.h"
#include "tests/app/cli.h"
#include "tests/db/sample_records.h"

namespace teamtune::app {
namespace {

using testing::teamtune;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> result;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) result.push_back(line);
  return result;
}

class DbCommandsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(::testing::TempDir() + "/teamtune_db_commands_" + std::to_string(::getpid()));
    std::filesystem::create_directories(*dir_);
    file_ = new std::string((*dir_ / "runs.db").string());
    db::Writer writer(*file_);
    const db::RunHandle overnight = writer.create_or_find_run(db::sample::run("overnight", 6));
    for (int number = 1; number <= 9; ++number) {
      db::TrialRecord trial = db::sample::trial(number, 6);
      if (number == 4) {
        trial.status = db::TrialStatus::kFailed;
        trial.objective.reset();
        trial.standard_error.reset();
        trial.failure_reason = "worker 1 exited, code 3";
        trial.matches.resize(2);
      }
      const std::int64_t trial_id = writer.record_trial(overnight.id, trial);
      // trials 2 and 5 race: a second training block, then two final blocks; the race
      // chooses trial 2, whatever the objectives say
      if (number == 2 || number == 5) {
        writer.record_block(trial_id, db::sample::block(number, db::BlockKind::kTraining, 1, 6));
        writer.record_block(trial_id, db::sample::block(number, db::BlockKind::kFinal, 0, 6));
        writer.record_block(trial_id, db::sample::block(number, db::BlockKind::kFinal, 1, 6));
      }
      if (number == 2) chosen_ = trial_id;
    }
    writer.set_chosen_trial(overnight.id, chosen_);
    writer.set_run_status(overnight.id, db::RunStatus::kFinished);
    writer.create_or_find_run(db::sample::run("fresh, \"quoted\"", 2));
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
    delete file_;
  }

  static std::string db() { return " --db " + *file_; }

  static std::filesystem::path* dir_;
  static std::string* file_;
  static std::int64_t chosen_;  // trial 2 of 'overnight'
};

std::filesystem::path* DbCommandsTest::dir_ = nullptr;
std::string* DbCommandsTest::file_ = nullptr;
std::int64_t DbCommandsTest::chosen_ = 0;

TEST_F(DbCommandsTest, RunsListsEveryRunInEachFormat) {
  const auto table = teamtune("runs" + db());
  ASSERT_EQ(table.exit_code, 0) << table.err;
  const auto rows = lines(table.out);
  ASSERT_EQ(rows.size(), 3U) << table.out;
  EXPECT_EQ(rows[0].rfind("id  name", 0), 0U) << rows[0];
  EXPECT_EQ(rows[0].substr(rows[0].size() - 6), "chosen") << rows[0];
  EXPECT_NE(rows[1].find("overnight"), std::string::npos);
  EXPECT_NE(rows[1].find("finished"), std::string::npos);
  EXPECT_EQ(rows[1].substr(rows[1].size() - 4), "race") << "the race's choice is marked:\n" << table.out;
  EXPECT_NE(rows[2].find("fresh, \"quoted\""), std::string::npos);
  EXPECT_EQ(rows[2].find("race"), std::string::npos) << rows[2];

  const auto csv = teamtune("runs" + db() + " --format csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const auto csv_rows = lines(csv.out);
  ASSERT_EQ(csv_rows.size(), 3U);
  EXPECT_EQ(csv_rows[0],
            "id,name,algorithm,status,trials,failed,best_objective,best_se,best_trial,best_trial_id,seed,started_at,"
            "last_trial_at,ended_at,git_commit,chosen");
  EXPECT_EQ(csv_rows[1].rfind("1,overnight,LN_SBPLX,finished,9,1,", 0), 0U) << csv_rows[1];
  EXPECT_NE(csv_rows[1].find(",2," + std::to_string(chosen_) + ",42,"), std::string::npos) << csv_rows[1];
  EXPECT_EQ(csv_rows[1].substr(csv_rows[1].size() - 5), ",true") << csv_rows[1];
  EXPECT_EQ(csv_rows[2].rfind("2,\"fresh, \"\"quoted\"\"\",LN_SBPLX,running,0,0,,,,,42,", 0), 0U) << csv_rows[2];
  EXPECT_EQ(csv_rows[2].substr(csv_rows[2].size() - 6), ",false") << csv_rows[2];

  const auto json = teamtune("runs" + db() + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto runs = nlohmann::json::parse(json.out);
  ASSERT_EQ(runs.size(), 2U);
  EXPECT_EQ(runs[0]["name"], "overnight");
  EXPECT_EQ(runs[0]["trials"], 9);
  EXPECT_EQ(runs[0]["failed"], 1);
  EXPECT_TRUE(runs[0]["best_objective"].is_number());
  EXPECT_TRUE(runs[1]["best_objective"].is_null());
  // the race's choice is the best, though trials with a higher objective exist
  EXPECT_EQ(runs[0]["chosen"], true);
  EXPECT_EQ(runs[0]["best_trial_id"], chosen_);
  EXPECT_EQ(runs[0]["best_trial"], 2);
  const db::Reader reader(*file_);
  EXPECT_NE(reader.trials(1, db::TrialOrder::kObjective, 1).at(0).id, chosen_);
  EXPECT_EQ(runs[0]["best_objective"].get<double>(), *reader.trial(chosen_)->summary.objective);
  EXPECT_EQ(runs[1]["chosen"], false);
}

TEST_F(DbCommandsTest, TrialsAreBestFirstOrByNumber) {
  const db::Reader reader(*file_);
  const auto best = reader.trials(1, db::TrialOrder::kObjective, 3);
  const auto json = teamtune("trials" + db() + " --run overnight --top 3 --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto trials = nlohmann::json::parse(json.out);
  ASSERT_EQ(trials.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(trials[i]["number"], best[i].number);
    EXPECT_EQ(trials[i]["objective"].get<double>(), *best[i].objective);  // full precision
    EXPECT_EQ(trials[i]["params_hash"], base::hash_hex(best[i].params_hash));
    const bool raced = best[i].number == 2 || best[i].number == 5;
    EXPECT_EQ(trials[i]["training_blocks"], raced ? 2 : 1);
    EXPECT_EQ(trials[i]["final_blocks"], raced ? 2 : 0);
  }
  const auto by_number = teamtune("trials" + db() + " --run 1 --order number --format csv");
  ASSERT_EQ(by_number.exit_code, 0) << by_number.err;
  const auto rows = lines(by_number.out);
  ASSERT_EQ(rows.size(), 10U);
  // the columns of before, then the blocks: CSV read by position keeps working
  EXPECT_EQ(rows[0],
            "id,number,objective,se,status,match_count,wins,draws,losses,goals_for,goals_against,wall_seconds,"
            "finished_at,params_hash,failure_reason,training_blocks,final_blocks");
  EXPECT_EQ(rows[1].rfind("1,1,", 0), 0U) << rows[1];
  EXPECT_EQ(rows[1].substr(rows[1].size() - 4), ",1,0") << rows[1];
  EXPECT_EQ(rows[2].substr(rows[2].size() - 4), ",2,2") << rows[2];
  EXPECT_NE(rows[4].find(",failed,2,"), std::string::npos) << rows[4];
  EXPECT_NE(rows[4].find(",\"worker 1 exited, code 3\",0,0"), std::string::npos) << rows[4];

  const auto table = teamtune("trials" + db() + " --run overnight");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  const auto table_rows = lines(table.out);
  ASSERT_EQ(table_rows.size(), 10U);
  EXPECT_NE(table_rows.back().find("failed"), std::string::npos) << "failed trials last:\n" << table.out;
  // blocks: training+final, right after match_count
  EXPECT_NE(table_rows[0].find("match_count  blocks  wins"), std::string::npos) << table_rows[0];
  EXPECT_NE(table_rows.back().find("  2  0+0     "), std::string::npos) << table_rows.back();
  EXPECT_EQ(std::count_if(table_rows.begin(), table_rows.end(),
                          [](const std::string& row) { return row.find("  6  2+2     ") != std::string::npos; }),
            2);
  EXPECT_EQ(std::count_if(table_rows.begin(), table_rows.end(),
                          [](const std::string& row) { return row.find("  6  1+0     ") != std::string::npos; }),
            6);
  EXPECT_EQ(teamtune("trials" + db() + " --run fresh,\\ \\\"quoted\\\"").exit_code, 0);
}

TEST_F(DbCommandsTest, OneTrialShowsItsWeightsAndMatches) {
  const db::Reader reader(*file_);
  const auto trial = reader.trial_by_number(1, 2);
  ASSERT_TRUE(trial);
  const std::string id = std::to_string(trial->summary.id);
  const auto table = teamtune("trials" + db() + " --trial " + id + " --matches");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_EQ(table.out.rfind("trial " + id + ": run 'overnight' number 2, objective ", 0), 0U) << table.out;
  EXPECT_NE(table.out.find("situation       ball_near_goal"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find(base::hash_hex(trial->matches[5].state_hash)), std::string::npos) << table.out;

  const auto csv = teamtune("trials" + db() + " --trial " + id + " --matches --format csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const auto rows = lines(csv.out);
  ASSERT_EQ(rows.size(), 7U);
  EXPECT_EQ(rows[0], "position,seed,opponent,side,goals_for,goals_against,goal_difference,state_hash,wall_seconds,stats");

  const auto json = teamtune("trials" + db() + " --trial " + id + " --matches --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto document = nlohmann::json::parse(json.out);
  EXPECT_EQ(document["run"], "overnight");
  EXPECT_EQ(document["match_count"], 6);
  ASSERT_EQ(document["matches"].size(), 6U);
  EXPECT_EQ(document["matches"][0]["state_hash"], base::hash_hex(trial->matches[0].state_hash));
  EXPECT_TRUE(document["matches"][0]["stats"]["left"]["possession"].is_number());
  EXPECT_EQ(document["weights"].size(), 12U);

  const auto weights = teamtune("trials" + db() + " --trial " + id + " --format csv");
  ASSERT_EQ(weights.exit_code, 0);
  EXPECT_EQ(lines(weights.out).size(), 13U);
  EXPECT_EQ(lines(weights.out)[0], "situation,goal,value");
}

TEST_F(DbCommandsTest, OneTrialListsItsBlocksUnderItsSummary) {
  const db::Reader reader(*file_);
  const std::string id = std::to_string(chosen_);
  const auto blocks = reader.blocks(chosen_, true);
  ASSERT_EQ(blocks.size(), 4U);

  const auto table = teamtune("trials" + db() + " --trial " + id);
  ASSERT_EQ(table.exit_code, 0) << table.err;
  const auto rows = lines(table.out);
  ASSERT_GE(rows.size(), 7U) << table.out;
  EXPECT_EQ(rows[0].rfind("trial " + id + ": run 'overnight' number 2, objective ", 0), 0U) << table.out;
  EXPECT_EQ(rows[2].rfind("kind      block  objective      se  match_count", 0), 0U) << table.out;
  char objective[32];
  std::snprintf(objective, sizeof objective, "%.4f", blocks[3].objective);
  EXPECT_EQ(rows[3].rfind("training      0", 0), 0U) << table.out;
  EXPECT_EQ(rows[4].rfind("training      1", 0), 0U) << table.out;
  EXPECT_EQ(rows[5].rfind("final         0", 0), 0U) << table.out;
  EXPECT_EQ(rows[6].rfind("final         1", 0), 0U) << table.out;
  EXPECT_NE(rows[6].find(objective), std::string::npos) << rows[6];
  EXPECT_TRUE(rows[7].empty()) << table.out;
  EXPECT_EQ(rows[8].rfind("situation", 0), 0U) << table.out;
  // the further blocks' matches only with --matches, each under its block's name
  EXPECT_EQ(table.out.find(base::hash_hex(blocks[3].matches[0].state_hash)), std::string::npos);
  const auto with_matches = teamtune("trials" + db() + " --trial " + id + " --matches");
  ASSERT_EQ(with_matches.exit_code, 0) << with_matches.err;
  const std::size_t heading = with_matches.out.find("\nfinal block 1:\nposition");
  ASSERT_NE(heading, std::string::npos) << with_matches.out;
  EXPECT_NE(with_matches.out.find(base::hash_hex(blocks[3].matches[5].state_hash), heading), std::string::npos);
  EXPECT_NE(with_matches.out.find("\ntraining block 1:\n"), std::string::npos);
  EXPECT_EQ(with_matches.out.find("training block 0:"), std::string::npos) << "block 0's are the trial's own";

  const auto json = teamtune("trials" + db() + " --trial " + id + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto document = nlohmann::json::parse(json.out);
  EXPECT_EQ(document["training_blocks"], 2);
  EXPECT_EQ(document["final_blocks"], 2);
  ASSERT_EQ(document["blocks"].size(), 4U);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& block = document["blocks"][i];
    EXPECT_EQ(block["kind"], std::string(db::to_string(blocks[i].kind)));
    EXPECT_EQ(block["block"], blocks[i].block);
    EXPECT_EQ(block["objective"].get<double>(), blocks[i].objective);
    EXPECT_EQ(block["match_count"], 6);
    EXPECT_EQ(block["terms"], nlohmann::json::parse(blocks[i].terms_json));
    EXPECT_FALSE(block.contains("matches"));
  }
  EXPECT_FALSE(document.contains("matches"));
  const auto json_matches = teamtune("trials" + db() + " --trial " + id + " --matches --format json");
  ASSERT_EQ(json_matches.exit_code, 0) << json_matches.err;
  const auto full = nlohmann::json::parse(json_matches.out);
  ASSERT_EQ(full["blocks"][2]["matches"].size(), 6U);
  EXPECT_EQ(full["blocks"][2]["matches"][5]["state_hash"], base::hash_hex(blocks[2].matches[5].state_hash));
  EXPECT_TRUE(full["blocks"][2]["matches"][0]["stats"].is_object());
  EXPECT_EQ(full["matches"], full["blocks"][0]["matches"]);  // the trial's own are training block 0's

  // CSV of the matches stays the trial's own
  const auto csv = teamtune("trials" + db() + " --trial " + id + " --matches --format csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(lines(csv.out).size(), 7U);
  EXPECT_EQ(csv.out.find(base::hash_hex(blocks[3].matches[0].state_hash)), std::string::npos);

  // a failed trial has no blocks to list
  const auto failed = reader.trial_by_number(1, 4);
  const auto failed_table = teamtune("trials" + db() + " --trial " + std::to_string(failed->summary.id));
  ASSERT_EQ(failed_table.exit_code, 0) << failed_table.err;
  EXPECT_EQ(lines(failed_table.out).at(2).rfind("situation", 0), 0U) << failed_table.out;
  const auto failed_json =
      teamtune("trials" + db() + " --trial " + std::to_string(failed->summary.id) + " --format json");
  EXPECT_TRUE(nlohmann::json::parse(failed_json.out)["blocks"].empty());
}

TEST_F(DbCommandsTest, AFileWithoutRacesListsAsBeforeRacesExisted) {
  // no chosen column, no blocks column, no blocks table: the tables of schema version 1
  const std::string file = (*dir_ / "no_race.db").string();
  {
    db::Writer writer(file);
    const db::RunHandle run = writer.create_or_find_run(db::sample::run("plain", 4));
    for (int number = 1; number <= 3; ++number) writer.record_trial(run.id, db::sample::trial(number, 4));
  }
  const auto runs = teamtune("runs --db " + file);
  ASSERT_EQ(runs.exit_code, 0) << runs.err;
  const auto run_rows = lines(runs.out);
  ASSERT_EQ(run_rows.size(), 2U) << runs.out;
  EXPECT_EQ(run_rows[0].substr(run_rows[0].size() - 13), "last_trial_at") << run_rows[0];

  const auto trials = teamtune("trials --db " + file + " --run plain");
  ASSERT_EQ(trials.exit_code, 0) << trials.err;
  const auto trial_rows = lines(trials.out);
  ASSERT_EQ(trial_rows.size(), 4U) << trials.out;
  EXPECT_NE(trial_rows[0].find("match_count  wins"), std::string::npos) << trial_rows[0];
  EXPECT_EQ(trials.out.find("blocks"), std::string::npos) << trials.out;
  // CSV and JSON keep their columns whatever the file holds
  const auto csv = teamtune("trials --db " + file + " --run plain --format csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(lines(csv.out)[1].substr(lines(csv.out)[1].size() - 4), ",1,0") << csv.out;

  const std::string id = std::to_string(db::Reader(file).trial_by_number(1, 2)->summary.id);
  const auto show = teamtune("trials --db " + file + " --trial " + id);
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_EQ(lines(show.out).at(2).rfind("situation", 0), 0U) << show.out;
  const auto json = teamtune("trials --db " + file + " --trial " + id + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto document = nlohmann::json::parse(json.out);
  ASSERT_EQ(document["blocks"].size(), 1U);
  EXPECT_EQ(document["blocks"][0]["kind"], "training");
  EXPECT_EQ(document["blocks"][0]["block"], 0);
  EXPECT_EQ(document["blocks"][0]["objective"], document["objective"]);
}

TEST_F(DbCommandsTest, BadUsageAndBadFilesAreOneLineAndExitTwo) {
  const std::string missing = (*dir_ / "missing.db").string();
  const std::string text = (*dir_ / "notes.txt").string();
  std::ofstream(text) << "not a database\n";
  struct Case {
    std::string arguments;
    std::string expected;
  };
  const std::vector<Case> cases{
      {"runs --db " + missing, missing + ": no such database file"},
      {"trials --db " + missing + " --run x", missing + ": no such database file"},
      {"runs --db " + text, text + ": not a SQLite database"},
      {"trials" + db() + " --run nobody", *file_ + ": no run named or numbered 'nobody'"},
      {"trials" + db() + " --trial 999", *file_ + ": no trial with id 999"},
      {"trials" + db(), "give either --run R (a list) or --trial ID (one trial)"},
      {"trials" + db() + " --run overnight --trial 1", "--run excludes --trial"},
      {"trials" + db() + " --run overnight --matches", "--matches requires --trial"},
      {"trials" + db() + " --run overnight --top 0", "--top"},
      {"trials" + db() + " --run overnight --order best", "--order"},
      {"runs" + db() + " --format xml", "--format"},
      {"runs", "--db is required"},
  };
  for (const Case& c : cases) {
    const auto run = teamtune(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments;
    EXPECT_EQ(run.err_lines(), 1) << c.arguments << ": " << run.err;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << c.arguments << ": " << run.err;
    EXPECT_TRUE(run.out.empty()) << c.arguments;
  }
  EXPECT_FALSE(std::filesystem::exists(missing));
  EXPECT_EQ(testing::read_file(text), "not a database\n");
}

// Names stored by an older teamtune (or written in past it) may hold anything: the table
// keeps one row per run, sends the terminal no control character, and pads by columns.
TEST_F(DbCommandsTest, ControlCharactersAndWideCharactersInNamesKeepTheTableAligned) {
  const std::string file = (*dir_ / "names.db").string();
  {
    db::Writer writer(file);
    for (const char* name : {"evil\n\x1b[31mred\tx\r", "\xff\xfe", "\u65e5\u672c\u8a9e \u00e4", "plain"}) {
      writer.create_or_find_run(db::sample::run(name, 2));
    }
  }
  const auto out = teamtune("runs --db " + file);
  ASSERT_EQ(out.exit_code, 0) << out.err;
  const std::vector<std::string> rows = lines(out.out);
  ASSERT_EQ(rows.size(), 5U) << out.out;
  for (const char c : out.out) EXPECT_TRUE(c == '\n' || static_cast<unsigned char>(c) >= 0x20) << out.out;
  EXPECT_NE(out.out.find("evil\\n\\x1b[31mred\\tx\\r"), std::string::npos) << out.out;
  EXPECT_NE(out.out.find("\\xff\\xfe"), std::string::npos) << out.out;
  // the algorithm column starts at the same terminal column in every row
  const std::size_t column = base::display_width(rows[0].substr(0, rows[0].find("algorithm")));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_EQ(base::display_width(rows[i].substr(0, rows[i].find("LN_SBPLX"))), column) << rows[i];
  }
  const auto json_out = teamtune("runs --db " + file + " --format json");
  EXPECT_EQ(json_out.exit_code, 0) << json_out.err;  // not UTF-8: shown as U+FFFD, not an internal error
  EXPECT_EQ(nlohmann::json::parse(json_out.out).size(), 4U);
}

// Stored JSON the schema's CHECKs would have kept out, put in past them (as a flipped
// byte on disk would): reading it names the file, the row and the column, exit 2.
TEST_F(DbCommandsTest, DamagedStoredJsonIsNamedWithItsRowAndExitsTwo) {
  const std::string copy = (*dir_ / "damaged-json.db").string();
  std::filesystem::copy_file(*file_, copy, std::filesystem::copy_options::overwrite_existing);
  std::int64_t trial_id = 0;
  {
    SQLite::Database raw(copy, SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA ignore_check_constraints = ON");
    trial_id = raw.execAndGet("SELECT trial_id FROM trials WHERE number = 3").getInt64();
    raw.exec("UPDATE matches SET stats_json = '{\"left\": {\"possession\": 0.5,, }' WHERE trial_id = " +
             std::to_string(trial_id));
    raw.exec("UPDATE trial_blocks SET terms_json = '{\"goals\": [[[' WHERE trial_id = " + std::to_string(chosen_));
  }
  const auto matches = teamtune("trials --db " + copy + " --trial " + std::to_string(trial_id) + " --matches --format json");
  EXPECT_EQ(matches.exit_code, 2) << matches.err;
  EXPECT_EQ(matches.err_lines(), 1) << matches.err;
  EXPECT_NE(matches.err.find(copy + ": trial " + std::to_string(trial_id) + ": match of seed "), std::string::npos)
      << matches.err;
  EXPECT_NE(matches.err.find(": matches.stats_json: left: not valid JSON (byte "), std::string::npos) << matches.err;
  const auto blocks = teamtune("trials --db " + copy + " --trial " + std::to_string(chosen_) + " --format json");
  EXPECT_EQ(blocks.exit_code, 2) << blocks.err;
  EXPECT_NE(blocks.err.find(": training block 0: trial_blocks.terms_json: goals: not valid JSON (byte 14: the text ends"),
            std::string::npos)
      << blocks.err;
  // the table shows the stored text as it is, without reading it as JSON
  EXPECT_EQ(teamtune("trials --db " + copy + " --trial " + std::to_string(trial_id) + " --matches").exit_code, 0);
}

}  // namespace
}  // namespace teamtune::app
