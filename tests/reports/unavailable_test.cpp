// A build without reports/ (TEAMTUNE_REPORTS=OFF, registered only there): teamtune report,
// serve, replay and match --replay say in one line that this build cannot, naming the
// option, exit 2 and write nothing, whatever else the command line holds; the match
// record, which simcore writes, is written as in every build.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tests/app/cli.h"
#include "tests/db/temp_dir.h"

namespace teamtune::reports {
namespace {

using app::testing::read_file;
using app::testing::teamtune;

void expect_refused(const std::string& arguments, const std::string& command) {
  const auto run = teamtune(arguments);
  EXPECT_EQ(run.exit_code, 2) << arguments;
  EXPECT_EQ(run.err_lines(), 1) << arguments << ": " << run.err;
  EXPECT_EQ(run.err.rfind("teamtune: " + command + ": this teamtune was built without report support", 0), 0u)
      << arguments << ": " << run.err;
  EXPECT_NE(run.err.find("TEAMTUNE_REPORTS=ON"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty()) << arguments << ": " << run.out;
}

TEST(WithoutReports, ReportAndReplaySaySoAndWriteNothing) {
  const db::testing::TempDir directory;
  const std::string page = (directory / "page.html").string();
  const std::string database = (directory / "t.db").string();
  expect_refused("report --db " + database + " -o " + page, "report");
  expect_refused("report --db " + database + " --run overnight --top 3 -o " + page, "report");
  expect_refused("report", "report");  // not "--db is required": the command itself is missing
  expect_refused("replay --record " + (directory / "r.json").string() + " -o " + page, "replay");
  expect_refused("replay", "replay");
  expect_refused("serve --db " + database + " --port 0", "serve");
  expect_refused("serve", "serve");
  EXPECT_FALSE(std::filesystem::exists(page));
  EXPECT_FALSE(std::filesystem::exists(database));
  // --help still describes the command, and says it is not in this build
  const auto help = teamtune("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("not in this build: TEAMTUNE_REPORTS=OFF"), std::string::npos) << help.out;
}

TEST(WithoutReports, MatchReplayIsRefusedBeforeTheMatchIsPlayed) {
  const db::testing::TempDir directory;
  const std::string page = (directory / "replay.html").string();
  const std::string record = (directory / "record.json").string();
  expect_refused("match --seed 3 --left chaser --right idle --half-seconds 5 --replay " + page, "match --replay");
  // with --record too: nothing is played, so no record either
  expect_refused("match --seed 3 --left chaser --right idle --half-seconds 5 --record " + record + " --replay " + page,
                 "match --replay");
  EXPECT_FALSE(std::filesystem::exists(page));
  EXPECT_FALSE(std::filesystem::exists(record));
}

TEST(WithoutReports, MatchRecordIsWritten) {
  const db::testing::TempDir directory;
  const std::string record = (directory / "record.json").string();
  const auto run = teamtune("match --seed 3 --left chaser --right idle --half-seconds 5 --record " + record);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json document = nlohmann::json::parse(read_file(record));
  EXPECT_EQ(document["format"], "teamtune-match-record");
  EXPECT_EQ(document["teams"]["left"], "chaser");
  EXPECT_EQ(document["teams"]["right"], "idle");
  EXPECT_FALSE(document["frames"].empty());
}

}  // namespace
}  // namespace teamtune::reports
