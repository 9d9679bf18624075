// teamtune trials --trial: the behaviour profile of a trial of a real tuning run, beside
// the run's trial of the default weights, in the three formats; the sums equal those of
// the trial's stored match statistics; a bad --beside and a damaged stored profile (in
// JSON; a table notes it) are one line and exit 2 that leave the file as it was.
#include <SQLiteCpp/Database.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "db/reader.h"
#include "tests/app/cli.h"
#include "tests/db/temp_dir.h"

namespace teamtune::app {
namespace {

using testing::read_file;
using testing::teamtune;

class ProfileCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new db::testing::TempDir();
    file_ = new std::string((dir_->path() / "p.db").string());
    // three trials of COBYLA from the default weights: trial 1 plays them
    const auto tune = teamtune("tune --db " + *file_ +
                               " --run p --max-evals 3 --matches 4 --half-seconds 30 --opponents simple "
                               "--validation-matches 0 --workers 2 --quiet");
    ASSERT_EQ(tune.exit_code, 0) << tune.err;
  }
  static void TearDownTestSuite() {
    delete file_;
    delete dir_;
  }
  static std::int64_t trial_id(int number) {
    const db::Reader reader(*file_);
    return reader.trial_by_number(reader.find_run("p")->id, number)->summary.id;
  }
  static std::string db() { return " --db " + *file_; }

  static db::testing::TempDir* dir_;
  static std::string* file_;
};

db::testing::TempDir* ProfileCommandTest::dir_ = nullptr;
std::string* ProfileCommandTest::file_ = nullptr;

TEST_F(ProfileCommandTest, ATrialsProfileSumsItsMatchesBesideTheDefaultWeights) {
  const std::string id = std::to_string(trial_id(3));
  const std::string default_id = std::to_string(trial_id(1));
  const auto json = teamtune("trials" + db() + " --trial " + id + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json profile = nlohmann::json::parse(json.out).at("profile");
  EXPECT_EQ(profile["matches"], 4);
  EXPECT_EQ(profile["beside_trial"].dump(), default_id) << "trial 1 plays the default weights";

  // the rows against the trial's stored statistics, summed here: kicks per (situation, kind)
  std::map<std::pair<std::string, std::string>, long> kicks;
  const db::Reader reader(*file_);
  const std::optional<db::TrialDetail> trial = reader.trial(trial_id(3));
  for (const db::MatchRow& match : trial->matches) {
    const nlohmann::json stats = nlohmann::json::parse(match.stats_json);
    const char* side = match.side == db::Side::kLeft ? "left" : "right";
    for (const auto& [situation, kinds] : stats.at(side).at("profile").items()) {
      for (const auto& [kind, cell] : kinds.items()) kicks[{situation, kind}] += cell[1].get<long>();
    }
  }
  std::map<std::string, double> chosen;  // per situation, the kinds' shares
  long total = 0;
  for (const nlohmann::json& row : profile["rows"]) {
    const std::pair<std::string, std::string> key{row["situation"], row["kind"]};
    EXPECT_EQ(row["kicks"].get<long>(), kicks.count(key) ? kicks[key] : 0) << key.first << " " << key.second;
    chosen[key.first] += row["chosen"].get<double>();
    total += row["kicks"].get<long>();
    EXPECT_TRUE(row.contains("beside_chosen"));
  }
  EXPECT_GT(total, 0);
  for (const auto& [situation, sum] : chosen) {
    if (sum > 0) {
      EXPECT_NEAR(sum, 1.0, 1e-9) << situation;
    }
  }

  const auto table = teamtune("trials" + db() + " --trial " + id);
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("behaviour profile over 4 matches, beside trial " + default_id + " (the default weights)"),
            std::string::npos)
      << table.out;
  const auto csv = teamtune("trials" + db() + " --trial " + id + " --format csv --profile");
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')),
            "situation,of_decisions,kind,chosen,kicks,success,beside_of_decisions,beside_chosen,beside_kicks,"
            "beside_success");

  // the default weights' own trial has nothing beside it unless asked
  const auto own = teamtune("trials" + db() + " --trial " + default_id + " --format json");
  ASSERT_EQ(own.exit_code, 0) << own.err;
  EXPECT_TRUE(nlohmann::json::parse(own.out)["profile"]["beside_trial"].is_null());
  const auto asked = teamtune("trials" + db() + " --trial " + default_id + " --beside " + id + " --format json");
  ASSERT_EQ(asked.exit_code, 0) << asked.err;
  EXPECT_EQ(nlohmann::json::parse(asked.out)["profile"]["beside_trial"].dump(), id);
}

// The report's Behaviour section: the best trial's profile beside the default trial's,
// the same rows and sentences as trials --trial prints.
TEST_F(ProfileCommandTest, TheReportShowsTheBestTrialsProfileBesideTheDefault) {
  if (!TEAMTUNE_WITH_REPORTS) GTEST_SKIP() << "built without reports (TEAMTUNE_REPORTS=OFF)";
  const std::string page = (dir_->path() / "report.html").string();
  const auto report = teamtune("report" + db() + " -o " + page);
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const std::string html = read_file(page);
  const std::size_t at = html.find("<div class=\"block\" id=\"run-1-profile\">");
  ASSERT_NE(at, std::string::npos);
  const std::string section = html.substr(at, html.find("</div>\n</div>", at) - at);

  const db::Reader reader(*file_);
  const db::TrialSummary best = reader.trials(reader.find_run("p")->id, db::TrialOrder::kObjective, 1).at(0);
  const auto json = teamtune("trials" + db() + " --trial " + std::to_string(best.id) + " --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json profile = nlohmann::json::parse(json.out)["profile"];
  EXPECT_NE(section.find("best trial #" + std::to_string(best.number) + "'s 4 matches"), std::string::npos) << section;
  if (best.number != 1) {
    EXPECT_NE(section.find("beside trial #1 (the default weights"), std::string::npos) << section;
  }
  int rows = 0;
  for (std::size_t p = section.find("<tr><td>"); p != std::string::npos; p = section.find("<tr><td>", p + 1)) ++rows;
  EXPECT_EQ(rows, static_cast<int>(profile["rows"].size()));
  for (const nlohmann::json& line : profile["contrasts"]) {
    EXPECT_NE(section.find("<li>" + line.get<std::string>() + "</li>"), std::string::npos) << line;
  }
}

TEST_F(ProfileCommandTest, BadInputIsOneLineAndLeavesTheFile) {
  const std::string id = std::to_string(trial_id(2));
  const auto missing = teamtune("trials" + db() + " --trial " + id + " --beside 999");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err_lines(), 1) << missing.err;
  EXPECT_NE(missing.err.find(*file_ + ": --beside 999: no trial with that id"), std::string::npos) << missing.err;
  EXPECT_EQ(teamtune("trials" + db() + " --run p --beside 1").exit_code, 2) << "--beside needs --trial";

  const std::string copy = (dir_->path() / "damaged.db").string();
  std::filesystem::copy_file(*file_, copy);
  {
    SQLite::Database database(copy, SQLite::OPEN_READWRITE);
    database.exec("UPDATE matches SET stats_json = json_set(stats_json, '$.left.profile.ours_attack.shoot', "
                  "json('[1, -2, 0, 0]')), stats_json = json_set(stats_json, '$.right.profile.ours_attack.shoot', "
                  "json('[1, -2, 0, 0]'))");
  }
  const std::string before = read_file(copy);
  const auto damaged = teamtune("trials --db " + copy + " --trial " + id + " --format json");
  EXPECT_EQ(damaged.exit_code, 2);
  EXPECT_EQ(damaged.err_lines(), 1) << damaged.err;
  EXPECT_NE(damaged.err.find("matches.stats_json: "), std::string::npos) << damaged.err;
  EXPECT_NE(damaged.err.find(".profile.ours_attack.shoot = [1,-2,0,0]: must be [decisions, kicks, kept, on_target]"),
            std::string::npos)
      << damaged.err;
  // a table shows damaged statistics as text, to look at them: the profile is a note there
  const auto table = teamtune("trials --db " + copy + " --trial " + id + " --matches");
  EXPECT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("behaviour profile: not shown: " + copy + ": trial " + id + ": match of seed "),
            std::string::npos)
      << table.out;
  EXPECT_EQ(read_file(copy), before);
}

}  // namespace
}  // namespace teamtune::app
