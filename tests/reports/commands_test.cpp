// teamtune report, teamtune replay and teamtune match --replay as a user runs them: the
// real binary on a real database and real match records. Bad input exits 2 with one
// line on stderr naming the file and what is wrong, writes nothing, and leaves the
// database and an earlier page as they were.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/app/cli.h"
#include "tests/db/temp_dir.h"
#include "tests/reports/fixture_database.h"

namespace teamtune::reports {
namespace {

using app::testing::read_file;
using app::testing::teamtune;
using nlohmann::json;

class ReportCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::FixtureOptions options;
    options.trials = 20;
    options.second_trials = 8;
    options.matches = 4;
    options.validation_matches = 4;
    testing::write_fixture_database(database(), options);
    for (const char* suffix : {"-wal", "-shm"}) std::filesystem::remove(database().string() + suffix);
    stored_ = read_file(database().string());
  }
  std::filesystem::path database() const { return directory_ / "trials.db"; }
  std::string page() const { return (directory_ / "report.html").string(); }
  void expect_database_unchanged() const { EXPECT_EQ(read_file(database().string()), stored_); }

  db::testing::TempDir directory_;
  std::string stored_;
};

TEST_F(ReportCommandTest, WritesThePageAndSaysWhat) {
  const auto result = teamtune("report --db " + database().string() + " -o " + page());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.out.rfind(page() + ": 2 runs, 28 trials, ", 0), 0u) << result.out;
  const std::string html = read_file(page());
  EXPECT_NE(html.find("<title>teamtune report · overnight, &lt;script&gt;"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(page() + ".tmp"));
  expect_database_unchanged();
  // one run by name
  const auto one = teamtune("report --db " + database().string() + " --run overnight -o " + page());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out.rfind(page() + ": 1 run, 20 trials, ", 0), 0u) << one.out;
}

TEST_F(ReportCommandTest, BadInputExitsWith2InOneLineAndWritesNothing) {
  std::ofstream(page()) << "the earlier page";
  struct Case {
    std::string arguments;
    std::string message;
  };
  const std::string db = database().string();
  const std::string missing = (directory_ / "missing.db").string();
  const std::string not_sqlite = (directory_ / "notes.txt").string();
  std::ofstream(not_sqlite) << "not a database";
  const Case cases[] = {
      {"--db " + missing + " -o " + page(), missing + ": no such database file"},
      {"--db " + not_sqlite + " -o " + page(), not_sqlite + ": not a SQLite database"},
      {"--db " + db + " --run nightly -o " + page(), db + ": no run named or numbered 'nightly'"},
      {"--db " + db + " --run overnight --run 99 -o " + page(), db + ": no run named or numbered '99'"},
      {"--db " + db + " --top 0 -o " + page(), "--top: 0: must be at least 1"},
  };
  for (const Case& c : cases) {
    const auto result = teamtune("report " + c.arguments);
    EXPECT_EQ(result.exit_code, 2) << c.arguments;
    EXPECT_EQ(result.err_lines(), 1) << result.err;
    EXPECT_NE(result.err.find(c.message), std::string::npos) << result.err;
    EXPECT_EQ(read_file(page()), "the earlier page") << c.arguments;
  }
  const std::string nowhere = (directory_ / "no-such-dir" / "report.html").string();
  const auto result = teamtune("report --db " + db + " -o " + nowhere);
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(result.err, "teamtune: " + nowhere + ": cannot write the file (is the directory there and writable?)\n");
  EXPECT_EQ(read_file(not_sqlite), "not a database");
  expect_database_unchanged();
}

TEST_F(ReportCommandTest, AnOutputOntoTheDatabaseIsRefusedAndTheDatabaseKept) {
  const std::string db = database().string();
  const std::filesystem::path link = directory_ / "another-name.db";
  std::filesystem::create_hard_link(database(), link);
  const std::string same_by_path = (directory_ / "." / "trials.db").string();
  for (const std::string& arguments :
       {"report --db " + db + " -o " + db, "report --db " + db + " -o " + same_by_path,
        "report --db " + db + " -o " + link.string(), "report --db " + db + " -o " + db + "-wal",
        "best --db " + db + " --run overnight -o " + db, "best --db " + db + " --run overnight -o " + link.string(),
        "best --db " + db + " --run overnight -o " + db + "-shm"}) {
    const auto result = teamtune(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments;
    EXPECT_EQ(result.err_lines(), 1) << result.err;
    EXPECT_NE(result.err.find("the same file as"), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(db + "-wal")) << arguments;
    expect_database_unchanged();
  }
  // and the database still reads
  EXPECT_EQ(teamtune("runs --db " + db).exit_code, 0);
}

class ReplayCommandTest : public ::testing::Test {
 protected:
  std::string path(const char* name) const { return (directory_ / name).string(); }
  db::testing::TempDir directory_;
};

TEST_F(ReplayCommandTest, MatchAndReplayWriteTheSameViewerOfTheRecord) {
  const auto match = teamtune("match --seed 4 --left mrb --right chaser --half-seconds 3 --record " + path("r.json") +
                              " --replay " + path("from-match.html"));
  ASSERT_EQ(match.exit_code, 0) << match.err;
  const auto replay = teamtune("replay --record " + path("r.json") + " -o " + path("replay.html"));
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const json record = json::parse(read_file(path("r.json")));
  const json& last = record["frames"].back();
  EXPECT_EQ(replay.out, path("replay.html") + ": mrb " + last[4].dump() + " - " + last[5].dump() + " chaser, " +
                            std::to_string(record["frames"].size()) + " frames\n");
  // both embed the record itself (the viewer's data island)
  for (const char* page : {"from-match.html", "replay.html"}) {
    const std::string html = read_file(path(page));
    EXPECT_NE(html.find("<title>teamtune replay · mrb – chaser · seed 4</title>"), std::string::npos) << page;
    EXPECT_NE(html.find("\"hash\":\"" + record["result"]["hash"].get<std::string>() + "\""), std::string::npos) << page;
  }
}

TEST_F(ReplayCommandTest, AViewerOntoItsRecordOrARecordOntoAnInputIsRefused) {
  const auto match = teamtune("match --seed 4 --half-seconds 1 --record " + path("r.json"));
  ASSERT_EQ(match.exit_code, 0) << match.err;
  const std::string record = read_file(path("r.json"));
  const auto replay = teamtune("replay --record " + path("r.json") + " -o " + path("r.json"));
  EXPECT_EQ(replay.exit_code, 2);
  EXPECT_NE(replay.err.find("the same file as"), std::string::npos) << replay.err;
  EXPECT_EQ(read_file(path("r.json")), record);
  // a weights file played as --left, then overwritten by the record of the match
  std::ofstream(path("w.json")) << read_file(TEAMTUNE_SOURCE_DIR "/evaluator/data/default_weights.json");
  const std::string weights = read_file(path("w.json"));
  const auto onto = teamtune("match --left " + path("w.json") + " --half-seconds 1 --record " + path("w.json"));
  EXPECT_EQ(onto.exit_code, 2);
  EXPECT_NE(onto.err.find("(given as --left)"), std::string::npos) << onto.err;
  EXPECT_EQ(read_file(path("w.json")), weights);
}

TEST_F(ReplayCommandTest, BadRecordsExitWith2InOneLineNamingFileAndKey) {
  std::ofstream(path("truncated.json")) << "{\"format\": \"teamtune-match-record\", ";
  std::ofstream(path("other.json")) << R"({"format": "teamtune-weights", "version": 1})";
  std::ofstream(path("newer.json")) << R"({"format": "teamtune-match-record", "version": 2})";
  std::ofstream(path("headless.json")) << R"({"format": "teamtune-match-record", "version": 1})";
  struct Case {
    std::string file;
    std::string message;
  };
  const Case cases[] = {
      {path("missing.json"), path("missing.json") + ": cannot open the match record"},
      {path("truncated.json"), path("truncated.json") + ": not valid JSON (byte "},
      {path("other.json"), path("other.json") + ": format = \"teamtune-weights\": must be \"teamtune-match-record\""},
      {path("newer.json"), path("newer.json") + ": version = 2: this teamtune plays match records up to version 1"},
      {path("headless.json"), path("headless.json") + ": players_per_team: missing (not a teamtune match record?)"},
      {directory_.path().string(), directory_.path().string() + ": cannot read the match record from it: it is a directory"},
  };
  for (const Case& c : cases) {
    const auto result = teamtune("replay --record " + c.file + " -o " + path("out.html"));
    EXPECT_EQ(result.exit_code, 2) << c.file;
    EXPECT_EQ(result.err_lines(), 1) << result.err;
    EXPECT_NE(result.err.find(c.message), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(path("out.html"))) << c.file;
  }
}

}  // namespace
}  // namespace teamtune::reports
