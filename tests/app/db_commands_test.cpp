// teamtune runs and teamtune trials against a real database: the three formats, the
// orders, one trial with its matches, and one-line errors with exit 2 that leave files
// as they were.
#include <gtest/gtest.h>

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
      writer.record_trial(overnight.id, trial);
    }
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
};

std::filesystem::path* DbCommandsTest::dir_ = nullptr;
std::string* DbCommandsTest::file_ = nullptr;

TEST_F(DbCommandsTest, RunsListsEveryRunInEachFormat) {
  const auto table = teamtune("runs" + db());
  ASSERT_EQ(table.exit_code, 0) << table.err;
  const auto rows = lines(table.out);
  ASSERT_EQ(rows.size(), 3U) << table.out;
  EXPECT_EQ(rows[0].rfind("id  name", 0), 0U) << rows[0];
  EXPECT_NE(rows[1].find("overnight"), std::string::npos);
  EXPECT_NE(rows[1].find("finished"), std::string::npos);
  EXPECT_NE(rows[2].find("fresh, \"quoted\""), std::string::npos);

  const auto csv = teamtune("runs" + db() + " --format csv");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  const auto csv_rows = lines(csv.out);
  ASSERT_EQ(csv_rows.size(), 3U);
  EXPECT_EQ(csv_rows[0],
            "id,name,algorithm,status,trials,failed,best_objective,best_se,best_trial,best_trial_id,seed,started_at,"
            "last_trial_at,ended_at,git_commit");
  EXPECT_EQ(csv_rows[2].rfind("2,\"fresh, \"\"quoted\"\"\",LN_SBPLX,running,0,0,,,,,42,", 0), 0U) << csv_rows[2];

  const auto json = teamtune("runs" + db() + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const auto runs = nlohmann::json::parse(json.out);
  ASSERT_EQ(runs.size(), 2U);
  EXPECT_EQ(runs[0]["name"], "overnight");
  EXPECT_EQ(runs[0]["trials"], 9);
  EXPECT_EQ(runs[0]["failed"], 1);
  EXPECT_TRUE(runs[0]["best_objective"].is_number());
  EXPECT_TRUE(runs[1]["best_objective"].is_null());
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
  }
  const auto by_number = teamtune("trials" + db() + " --run 1 --order number --format csv");
  ASSERT_EQ(by_number.exit_code, 0) << by_number.err;
  const auto rows = lines(by_number.out);
  ASSERT_EQ(rows.size(), 10U);
  EXPECT_EQ(rows[1].rfind("1,1,", 0), 0U) << rows[1];
  EXPECT_NE(rows[4].find(",failed,2,"), std::string::npos) << rows[4];
  EXPECT_NE(rows[4].find("worker 1 exited, code 3"), std::string::npos) << rows[4];

  const auto table = teamtune("trials" + db() + " --run overnight");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  const auto table_rows = lines(table.out);
  ASSERT_EQ(table_rows.size(), 10U);
  EXPECT_NE(table_rows.back().find("failed"), std::string::npos) << "failed trials last:\n" << table.out;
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

}  // namespace
}  // namespace teamtune::app
