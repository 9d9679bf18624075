// reports/: escaping, parameter importance, the report's data against the database, the
// page's self-containment, and the replay viewer's record checks.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <vector>

#include "agent/team.h"
#include "db/reader.h"
#include "reports/assets.h"
#include "reports/html.h"
#include "reports/importance.h"
#include "reports/replay.h"
#include "reports/report.h"
#include "tests/db/temp_dir.h"
#include "tests/reports/fixture_database.h"
#include "tuner/function_executor.h"
#include "process/progress.h"
#include "tuner/tuner.h"

namespace teamtune::reports {
namespace {

using nlohmann::json;
using testing::kXssRunName;

// ---- escaping ----

TEST(Html, EscapesEveryMarkupCharacter) {
  EXPECT_EQ(escape_html("<script>alert('x') & \"y\"</script>"),
            "&lt;script&gt;alert(&#39;x&#39;) &amp; &quot;y&quot;&lt;/script&gt;");
  EXPECT_EQ(escape_html("plain · ümlaut"), "plain · ümlaut");
}

TEST(Html, ScriptJsonCannotEndItsElementAndReadsBackEqual) {
  const json value{{"name", "</script><script>alert(1)</script><!-- & -->"}, {"x", 1.5}};
  const std::string text = script_json(value);
  EXPECT_EQ(text.find('<'), std::string::npos);
  EXPECT_EQ(text.find('>'), std::string::npos);
  EXPECT_EQ(text.find('&'), std::string::npos);
  EXPECT_EQ(json::parse(text), value);
}

TEST(Html, ScriptJsonReplacesInvalidUtf8) {
  const json value = std::string("bad \xff byte");
  EXPECT_EQ(json::parse(script_json(value)).get<std::string>(), "bad \xEF\xBF\xBD byte");
}

TEST(Html, InlineScriptDefusesClosingTagsAndComments) {
  EXPECT_EQ(inline_script("var a = '</script>'; var b = \"<!--\"; c < d;"),
            "var a = '\\x3c/script>'; var b = \"\\x3c!--\"; c < d;");
  EXPECT_EQ(inline_script("x = '</SCRIPT'"), "x = '\\x3c/SCRIPT'");
}

// ---- the inlined libraries ----

TEST(Assets, AreTheVersionsPinnedInThePackageLock) {
  std::ifstream in(std::string(TEAMTUNE_SOURCE_DIR) + "/package-lock.json");
  const json lock = json::parse(in);
  EXPECT_EQ(assets::vega_version(), lock["packages"]["node_modules/vega"]["version"].get<std::string>());
  EXPECT_EQ(assets::vega_lite_version(), lock["packages"]["node_modules/vega-lite"]["version"].get<std::string>());
  EXPECT_EQ(assets::vega_embed_version(), lock["packages"]["node_modules/vega-embed"]["version"].get<std::string>());
  // the UMD builds define the globals report.js uses
  EXPECT_NE(assets::vega_js().find(".vega={}"), std::string_view::npos);
  EXPECT_NE(assets::vega_lite_js().find(".vegaLite={}"), std::string_view::npos);
  EXPECT_NE(assets::vega_embed_js().find(".vegaEmbed="), std::string_view::npos);
  EXPECT_GT(assets::report_js().size(), 1000u);
  EXPECT_GT(assets::replay_js().size(), 1000u);
}

// ---- parameter importance ----

TEST(Importance, SpearmanOfMonotoneAndReversedData) {
  const std::vector<double> x{1, 2, 3, 4, 5};
  const std::vector<double> up{10, 20, 25, 100, 1000};
  const std::vector<double> down{5, 4, 3, 2, 1};
  EXPECT_DOUBLE_EQ(*spearman(x, up), 1.0);
  EXPECT_DOUBLE_EQ(*spearman(x, down), -1.0);
}

TEST(Importance, SpearmanWithTiesMatchesTheTextbookValue) {
  // ranks of y with the tie at 7 averaged: 1, 2, 3.5, 5, 3.5; Pearson of the ranks
  const std::vector<double> x{1, 2, 3, 4, 5};
  const std::vector<double> y{5, 6, 7, 8, 7};
  EXPECT_NEAR(*spearman(x, y), 0.8207826816681233, 1e-12);
}

TEST(Importance, NoCorrelationWithoutSpreadOrData) {
  const std::vector<double> constant{0.5, 0.5, 0.5, 0.5};
  const std::vector<double> y{1, 2, 3, 4};
  EXPECT_FALSE(spearman(constant, y));
  EXPECT_FALSE(spearman(std::vector<double>{1, 2}, std::vector<double>{1, 2}));
  EXPECT_FALSE(spearman(std::vector<double>{1, 2, 3}, std::vector<double>{1, 2}));
}

TEST(Importance, TrialsWithoutAWeightAreLeftOutOfItsCorrelation) {
  const double nan = std::nan("");
  const ImportanceResult result = parameter_importance(
      {{"s", "a"}, {"s", "b"}}, {{1, 2, nan, 4, 5}, {0.3, 0.3, 0.3, 0.3, 0.3}}, std::vector<double>{1, 2, 30, 4, 5});
  ASSERT_EQ(result.parameters.size(), 2u);
  EXPECT_DOUBLE_EQ(*result.parameters[0].rho, 1.0);
  EXPECT_DOUBLE_EQ(result.parameters[0].min, 1);
  EXPECT_DOUBLE_EQ(result.parameters[0].max, 5);
  EXPECT_FALSE(result.parameters[1].rho);  // not varied
  EXPECT_EQ(result.trials, 5);
  EXPECT_NEAR(result.threshold, 1.96 / 2.0, 1e-12);
}

// ---- the report against a fixture database ----

class ReportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    directory_ = new db::testing::TempDir();
    testing::FixtureOptions options;
    options.trials = 60;
    options.second_trials = 30;
    options.matches = 8;
    options.validation_matches = 10;
    testing::write_fixture_database(*directory_ / "fixture.db", options);
  }
  static void TearDownTestSuite() {
    delete directory_;
    directory_ = nullptr;
  }
  static std::filesystem::path database() { return *directory_ / "fixture.db"; }

  static ReportOptions options() {
    ReportOptions report;
    for (const auto& [situation, goal] : testing::fixture_parameters()) {
      if (report.situation_order.empty() || report.situation_order.back() != situation) {
        report.situation_order.push_back(situation);
      }
      if (std::find(report.goal_order.begin(), report.goal_order.end(), goal) == report.goal_order.end()) {
        report.goal_order.push_back(goal);
      }
    }
    report.generated_at = "2026-12-14T00:00:00Z";
    return report;
  }

  static db::testing::TempDir* directory_;
};

db::testing::TempDir* ReportTest::directory_ = nullptr;

TEST_F(ReportTest, BestSoFarIsTheDatabasesCurveWithTheHoldersError) {
  const db::Reader reader(database());
  const json data = report_data(reader, options());
  ASSERT_EQ(data["runs"].size(), 2u);
  for (const json& run : data["runs"]) {
    const std::vector<db::BestSoFarPoint> curve = reader.best_so_far(run["id"].get<std::int64_t>());
    const json& convergence = run["convergence"];
    ASSERT_EQ(convergence["number"].size(), curve.size());
    double best = -1e300;
    std::optional<double> best_error;
    const std::vector<db::TrialSummary> trials = reader.trials(run["id"].get<std::int64_t>(), db::TrialOrder::kNumber);
    for (std::size_t i = 0; i < curve.size(); ++i) {
      EXPECT_EQ(convergence["number"][i].get<int>(), curve[i].number);
      ASSERT_TRUE(curve[i].best_objective);
      EXPECT_EQ(convergence["best_objective"][i].get<double>(), *curve[i].best_objective);
      if (trials[i].objective && *trials[i].objective > best) {
        best = *trials[i].objective;
        best_error = trials[i].standard_error;
      }
      EXPECT_EQ(convergence["best_standard_error"][i].get<double>(), *best_error);
      EXPECT_EQ(convergence["objective"][i].is_null(), !curve[i].objective);
    }
  }
}

TEST_F(ReportTest, SummaryHeatmapAndValidationsComeFromTheRun) {
  const db::Reader reader(database());
  const json data = report_data(reader, options());
  const json& run = data["runs"][0];
  const db::RunSummary summary = *reader.find_run("overnight");
  EXPECT_EQ(run["name"], "overnight");
  EXPECT_EQ(run["summary"]["trials"].get<int>(), summary.trial_count);
  EXPECT_EQ(run["summary"]["failed_trials"].get<int>(), summary.failed_count);
  EXPECT_EQ(run["summary"]["best"]["trial_id"].get<std::int64_t>(), *summary.best_trial_id);
  EXPECT_EQ(run["summary"]["best"]["objective"].get<double>(), *summary.best_objective);
  // the settings, read through the tuner's parser from the stored config
  EXPECT_FALSE(run.contains("config_error")) << run["config_error"];
  EXPECT_EQ(run["config"]["format"], "teamtune-run-config");
  EXPECT_EQ(run["summary"]["budget"], json({{"max_evals", 80}, {"max_time_seconds", 8 * 3600.0}}));
  EXPECT_EQ(run["summary"]["opponents"], json({"chaser", "mrb"}));
  EXPECT_EQ(run["summary"]["tuned_situations"].size(), 11u);
  EXPECT_EQ(run["summary"]["tuned_goals"].size(), 10u);
  EXPECT_EQ(run["summary"]["lower"].get<double>(), 0.0);
  EXPECT_EQ(run["summary"]["upper"].get<double>(), 1.0);
  EXPECT_EQ(run["summary"]["validation_matches"].get<int>(), 10);
  EXPECT_EQ(run["summary"]["training_seeds"].get<int>(), 2);

  // the heatmap: catalogue order, the best trial's weights, the default from the validation
  const json& heatmap = run["heatmap"];
  EXPECT_EQ(heatmap["situations"][0], "own_restart");
  EXPECT_EQ(heatmap["goals"][0], "ball_near_opponent_goal");
  EXPECT_EQ(heatmap["goals"].size(), 10u);
  const std::vector<db::TrialParam> best = reader.weights(*summary.best_trial_id);
  for (const db::TrialParam& param : best) {
    const auto s = std::find(heatmap["situations"].begin(), heatmap["situations"].end(), param.situation) -
                   heatmap["situations"].begin();
    const auto g = std::find(heatmap["goals"].begin(), heatmap["goals"].end(), param.goal) - heatmap["goals"].begin();
    EXPECT_EQ(heatmap["best"]["values"][s][g].get<double>(), param.value);
  }
  EXPECT_EQ(heatmap["default"]["source"], "the weights of the run's 'default' validation");
  EXPECT_EQ(heatmap["default"]["values"][0][0].get<double>(),
            evaluator::Weights::defaults().get(evaluator::TacticalSituation::kOwnRestart,
                                               evaluator::GoalId::kBallNearOpponentGoal));

  ASSERT_EQ(run["validations"].size(), 2u);
  EXPECT_EQ(run["validations"][0]["label"], "best");
  EXPECT_EQ(run["validations"][0]["trial_number"].get<int>(), *summary.best_number);
  EXPECT_EQ(run["validations"][0]["training_objective"].get<double>(), *summary.best_objective);
  EXPECT_EQ(run["validations"][1]["matches"].get<int>(), 10);
  // match statistics: the best trial's training matches and both validations'
  ASSERT_EQ(run["match_stats"].size(), 3u);
  EXPECT_EQ(run["match_stats"][0]["matches"].size(), 8u);
  EXPECT_TRUE(run["match_stats"][0]["matches"][0]["team_agreement"].is_number());

  // importance over the ok trials; the weights never moved have no correlation
  const json& importance = run["importance"];
  EXPECT_EQ(importance["trials"].get<int>(), summary.trial_count - summary.failed_count);
  EXPECT_EQ(importance["parameters"].size(), 110u);

  // top trials, best first
  ASSERT_EQ(run["top_trials"].size(), 10u);
  EXPECT_EQ(run["top_trials"][0]["trial_id"].get<std::int64_t>(), *summary.best_trial_id);
  for (std::size_t k = 1; k < run["top_trials"].size(); ++k) {
    EXPECT_LE(run["top_trials"][k]["objective"].get<double>(), run["top_trials"][k - 1]["objective"].get<double>());
  }
}

TEST_F(ReportTest, ReferenceWeightsAreUsedWhenTheRunHasNoDefaultValidation) {
  const db::Reader reader(database());
  ReportOptions report = options();
  report.runs = {kXssRunName};
  report.default_weights = ReferenceWeights{{{"own_restart", "possession", 0.25}}, "the test's weights"};
  const json data = report_data(reader, report);
  ASSERT_EQ(data["runs"].size(), 1u);
  const json& heatmap = data["runs"][0]["heatmap"];
  EXPECT_EQ(heatmap["default"]["source"], "the test's weights");
  EXPECT_EQ(heatmap["default"]["values"][0][2].get<double>(), 0.25);
  EXPECT_TRUE(heatmap["default"]["values"][0][0].is_null());
  EXPECT_TRUE(data["runs"][0]["validations"].empty());
}

TEST_F(ReportTest, RunsAreChosenByNameOrIdAndUnknownOnesNamed) {
  const db::Reader reader(database());
  ReportOptions report = options();
  report.runs = {"2", "overnight", "2"};
  const json data = report_data(reader, report);
  ASSERT_EQ(data["runs"].size(), 2u);
  EXPECT_EQ(data["runs"][0]["name"], kXssRunName);
  EXPECT_EQ(data["runs"][1]["name"], "overnight");
  report.runs = {"nightly"};
  try {
    report_data(reader, report);
    FAIL() << "an unknown run must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no run named or numbered 'nightly'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fixture.db"), std::string::npos) << e.what();
  }
}

TEST_F(ReportTest, ThePageShowsUserDataAsTextAndLoadsNothing) {
  const db::Reader reader(database());
  const std::string html = render_report(report_data(reader, options()));
  // the XSS run name only ever appears escaped
  EXPECT_EQ(html.find(kXssRunName), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  // exactly our five script elements: the data island, three libraries, report.js
  const std::regex script_open("<script[\\s>]", std::regex::icase);
  EXPECT_EQ(std::distance(std::sregex_iterator(html.begin(), html.end(), script_open), std::sregex_iterator()), 5);
  // outside the script elements nothing would load: no src attributes, stylesheets, frames, images
  std::string markup;
  for (std::size_t at = 0; at < html.size();) {
    const std::size_t open = html.find("<script", at);
    markup += html.substr(at, open == std::string::npos ? std::string::npos : open - at);
    if (open == std::string::npos) break;
    const std::size_t close = html.find("</script>", open);
    ASSERT_NE(close, std::string::npos);
    markup += html.substr(open, html.find('>', open) - open + 1);
    at = close;
  }
  for (const char* pattern : {" src=", "<link", "<img", "<iframe", "<object", "<embed", "@import", "url("}) {
    EXPECT_EQ(markup.find(pattern), std::string::npos) << pattern;
  }
  EXPECT_NE(html.find("Content-Security-Policy\" content=\"default-src 'none'"), std::string::npos);
  // every section of docs/REPORTS.md
  for (const char* section : {"Runs side by side", "Run summary", "Convergence", "Weights: best trial beside the default",
                              "Parameter importance", "Training vs held-out validation", "Match statistics",
                              "Top trials"}) {
    EXPECT_NE(html.find(section), std::string::npos) << section;
  }
  for (const char* chart : {"data-chart=\"overlay\"", "data-chart=\"convergence\"", "data-chart=\"heatmap\"",
                            "data-chart=\"importance\"", "data-chart=\"validation\"", "data-chart=\"match-stats\""}) {
    EXPECT_NE(html.find(chart), std::string::npos) << chart;
  }
}

TEST_F(ReportTest, WrittenAtomicallyWithItsCounts) {
  const db::Reader reader(database());
  const std::filesystem::path file = *directory_ / "report.html";
  const WrittenReport written = write_report(reader, options(), file);
  EXPECT_EQ(written.runs, 2);
  EXPECT_EQ(written.trials, 90);
  EXPECT_EQ(written.bytes, std::filesystem::file_size(file));
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  EXPECT_THROW(write_report(reader, options(), *directory_ / "missing" / "report.html"), std::invalid_argument);
}

TEST_F(ReportTest, AnEmptyDatabaseGivesAPageWithoutCharts) {
  const std::filesystem::path file = *directory_ / "empty.db";
  { db::Writer writer(file); }
  const db::Reader reader(file);
  const std::string html = render_report(report_data(reader, options()));
  EXPECT_NE(html.find("The database has no tuning run yet."), std::string::npos);
  EXPECT_EQ(html.find("data-chart="), std::string::npos);
}

TEST_F(ReportTest, ARunTuningSomeWeightsOutlinesThemAndAFlatObjectiveHasNoImportanceChart) {
  const std::filesystem::path file = *directory_ / "flat.db";
  {
    db::Writer writer(file);
    tuner::RunConfig config = testing::run_config("LN_BOBYQA", 2, 0, 4);
    config.situations = tuner::parse_situations({"ours_attack"}, "--situations");
    config.goals = tuner::parse_goals({"possession", "shot_chance"}, "--goals");
    db::RunSpec spec;
    spec.name = "flat";
    spec.algorithm = "LN_BOBYQA";
    spec.config_json = config.to_json().dump();
    const db::RunHandle run = writer.create_or_find_run(spec);
    testing::Gaussian random(5);
    for (int number = 1; number <= 4; ++number) {
      db::TrialRecord trial;
      trial.number = number;
      trial.params = {{"ours_attack", "possession", 0.1 * number}, {"ours_attack", "shot_chance", 0.5}};
      for (int position = 1; position <= 2; ++position) trial.matches.push_back(testing::fixture_match(random, position, 0, 1));
      for (db::MatchRow& match : trial.matches) match.goals_for = match.goals_against = 1;
      testing::score(trial);
      writer.record_trial(run.id, trial);
    }
  }
  const db::Reader reader(file);
  ReportOptions report = options();
  ReferenceWeights defaults{{}, "the fixture's defaults"};
  const std::vector<double> values = testing::default_values();
  const auto names = testing::fixture_parameters();
  for (std::size_t p = 0; p < names.size(); ++p) defaults.values.push_back({names[p].first, names[p].second, values[p]});
  report.default_weights = defaults;
  const json data = report_data(reader, report);
  const std::string html = render_report(data);
  EXPECT_NE(html.find("1 situation × 2 goal functions"), std::string::npos);
  EXPECT_NE(html.find("Outlined cells: the weights this run tunes"), std::string::npos);
  // every trial drew, so nothing can be associated with the objective: a note, no chart
  EXPECT_NE(html.find("No weight and the objective both varied over the run's 4 successful trials"), std::string::npos);
  EXPECT_EQ(html.find("data-chart=\"importance\""), std::string::npos);
  EXPECT_NE(html.find("data-chart=\"convergence\""), std::string::npos);
  // the heatmap shows the defaults' weights too, in catalogue order; the trials hold only the tuned ones
  const json& heatmap = data["runs"][0]["heatmap"];
  ASSERT_EQ(heatmap["situations"].size(), 11u);
  EXPECT_EQ(heatmap["situations"][4], "ours_attack");
  EXPECT_EQ(heatmap["goals"][2], "possession");
  EXPECT_DOUBLE_EQ(heatmap["best"]["values"][4][2].get<double>(), 0.1);
  EXPECT_TRUE(heatmap["best"]["values"][0][0].is_null());
  // without them, only what the trials hold
  const json bare = report_data(reader, options())["runs"][0]["heatmap"];
  EXPECT_EQ(bare["situations"], json({"ours_attack"}));
  EXPECT_EQ(bare["goals"], json({"possession", "shot_chance"}));
  EXPECT_EQ(render_report(report_data(reader, options())).find("Outlined cells"), std::string::npos);
}

// A raced run made by the real coordinator on the search benchmark's executor: the report
// calls the final race's choice best, lists the candidates with what the race made of
// them, and shows the objective's terms.
TEST_F(ReportTest, ARacedRunShowsTheRaceAndTheObjectivesComponents) {
  const std::filesystem::path file = *directory_ / "raced.db";
  tuner::RunConfig config;
  config.algorithm = "CMAES";
  config.population = 6;
  config.situations = tuner::parse_situations({"ours_attack"}, "--situations");
  config.objective = tuner::Objective::parse("xg", "--objective");
  config.matches = 8;
  config.opponents = {agent::parse_team_spec("chaser")};
  config.validation_matches = 0;
  config.race = tuner::RaceRules{.level = 0.1, .max_blocks = 3, .final_candidates = 3, .final_blocks = 2};
  config.stopping.max_evals = 20;
  config.stopping.max_matches = 100000;  // never reached: here for the summary's budget
  const tuner::ParameterSpace space = config.space();
  tuner::NoisyFunction f;
  f.optimum.assign(static_cast<std::size_t>(space.dimension()), 0.9);
  f.scale = 20;  // steep: far points lose clearly and are dropped
  f.noise = 0.3;
  tuner::FunctionExecutor executor(space, f);
  std::ostringstream quiet;
  process::Progress progress(process::ProgressMode::kQuiet, quiet);
  const tuner::TuneOutcome outcome = tuner::tune({file, "raced", config}, executor, progress, nullptr);
  ASSERT_TRUE(outcome.best_trial_id);

  const db::Reader reader(file);
  const json run = report_data(reader, options())["runs"][0];
  EXPECT_EQ(run["summary"]["best"]["trial_id"], *outcome.best_trial_id);
  EXPECT_EQ(run["summary"]["budget"], json({{"max_evals", 20}, {"max_matches", 100000}}));
  EXPECT_NE(render_report(report_data(reader, options())).find("<dt>budget</dt><dd>20 evaluations, 100000 matches</dd>"),
            std::string::npos);
  const json& race = run["race"];
  ASSERT_TRUE(race.is_object());
  EXPECT_GT(race["dropped"].get<int>(), 0);
  int winners = 0;
  for (const json& candidate : race["candidates"]) {
    if (!candidate["decision"].is_null() && candidate["decision"]["kind"] == "race_final_winner") {
      ++winners;
      EXPECT_EQ(candidate["trial_id"], *outcome.best_trial_id);
      EXPECT_GT(candidate["final_blocks"].get<int>(), 0);
    }
  }
  EXPECT_EQ(winners, 1);
  EXPECT_EQ(run["objective"]["text"], "xg=1");
  EXPECT_TRUE(run["objective"]["trials"][0]["terms"].contains("xg"));
  const std::string html = render_report(report_data(reader, options()));
  EXPECT_NE(html.find("<h3>The race</h3>"), std::string::npos);
  EXPECT_NE(html.find("dropped: worse than the incumbent"), std::string::npos);
  EXPECT_NE(html.find("the final race's winner"), std::string::npos);
  EXPECT_NE(html.find("Objective and its components"), std::string::npos);
}

TEST_F(ReportTest, ARunWhoseConfigCannotBeReadSaysWhyAndShowsItAsStored) {
  // an older run, one with a field the tuner has since renamed, a foreign flat config
  json older = testing::run_config("LN_SBPLX", 4, 0, 10).to_json();
  older["version"] = 0;
  json renamed = testing::run_config("LN_SBPLX", 4, 0, 10).to_json();
  renamed["stopping"]["max_evaluations"] = renamed["stopping"]["max_evals"];
  renamed["stopping"].erase("max_evals");
  const std::pair<std::string, std::string> configs[] = {
      {"older", older.dump()},
      {"renamed", renamed.dump()},
      {"foreign", R"({"algorithm": "LN_SBPLX", "max_evals": 10, "opponents": ["<b>chaser</b>"]})"}};
  const std::filesystem::path file = *directory_ / "unreadable.db";
  {
    db::Writer writer(file);
    testing::Gaussian random(3);
    for (const auto& [name, text] : configs) {
      db::RunSpec spec;
      spec.name = name;
      spec.algorithm = "LN_SBPLX";
      spec.config_json = text;
      const db::RunHandle run = writer.create_or_find_run(spec);
      db::TrialRecord trial;
      trial.number = 1;
      trial.params = {{"ours_attack", "possession", 0.5}};
      for (int position = 1; position <= 4; ++position) trial.matches.push_back(testing::fixture_match(random, position, 0, 1000));
      testing::score(trial);
      writer.record_trial(run.id, trial);
    }
  }
  const db::Reader reader(file);
  const json data = report_data(reader, options());
  ASSERT_EQ(data["runs"].size(), 3u);
  const std::string reasons[] = {"run 1: runs.config_json: version = 0: this teamtune reads run config versions 1 to 2",
                                 "run 2: runs.config_json: stopping.max_evaluations = 10: unknown key",
                                 "run 3: runs.config_json: max_evals = 10: unknown key"};
  for (std::size_t r = 0; r < 3; ++r) {
    const json& run = data["runs"][r];
    SCOPED_TRACE(run["name"].get<std::string>());
    ASSERT_TRUE(run["config_error"].is_string());
    EXPECT_EQ(run["config_error"], reasons[r]);
    // no setting is made up: the summary has only what the trials and the run row give
    for (const char* key : {"budget", "opponents", "lower", "upper", "tuned_situations", "tuned_goals",
                            "validation_matches"}) {
      EXPECT_FALSE(run["summary"].contains(key)) << key;
    }
    EXPECT_EQ(run["summary"]["trials"].get<int>(), 1);
    EXPECT_EQ(run["config"], json::parse(configs[r].second));
  }

  // the page: the reason, and the config as stored, open; none of the settings' facts
  ReportOptions one = options();
  one.runs = {"renamed"};
  std::string html = render_report(report_data(reader, one));
  EXPECT_NE(html.find("The run config could not be read, so its budget, opponents, tuned weights, bounds and held-out "
                      "matches are not shown: run 2: runs.config_json: stopping.max_evaluations = 10: unknown key"),
            std::string::npos);
  EXPECT_NE(html.find("<details open><summary>run config (JSON, as stored)</summary><pre class=\"config\">{\n  "
                      "&quot;algorithm&quot;: &quot;LN_SBPLX&quot;"),
            std::string::npos);
  EXPECT_NE(html.find("&quot;max_evaluations&quot;: 10"), std::string::npos);
  for (const char* fact : {"<dt>budget</dt>", "<dt>opponents</dt>", "<dt>tuned weights</dt>", "<dt>bounds</dt>",
                           "<dt>held-out matches</dt>"}) {
    EXPECT_EQ(html.find(fact), std::string::npos) << fact;
  }
  EXPECT_NE(html.find("<dt>training seeds</dt>"), std::string::npos);
  EXPECT_NE(html.find("Which weights the run tunes is not known: its config could not be read."), std::string::npos);
  // the stored config is escaped like every string from the database
  one.runs = {"foreign"};
  html = render_report(report_data(reader, one));
  EXPECT_NE(html.find("run 3: runs.config_json: max_evals = 10: unknown key"), std::string::npos);
  EXPECT_NE(html.find("&quot;&lt;b&gt;chaser&lt;/b&gt;&quot;"), std::string::npos);
  EXPECT_EQ(html.find("<b>chaser"), std::string::npos);
  // and a readable config has neither
  const db::Reader fixture(database());
  html = render_report(report_data(fixture, options()));
  EXPECT_EQ(html.find("could not be read"), std::string::npos);
  EXPECT_NE(html.find("<dt>budget</dt><dd>80 evaluations, 8 h 0 min of trials</dd>"), std::string::npos);
}

// ---- the replay viewer ----

json small_record() {
  json record{{"format", "teamtune-match-record"},
              {"version", 1},
              {"seed", 3},
              {"teams", {{"left", "<b>mrb</b>"}, {"right", "chaser"}}},
              {"field", {{"length", 105.0}, {"width", 68.0}, {"goal_width", 7.32}}},
              {"players_per_team", 1},
              {"modes", {"before_kick_off", "kick_off", "play_on"}},
              {"situations", {"own_restart"}},
              {"team_actions", {{"327680", "formation"}}},
              {"frames", json::array()}};
  for (int i = 0; i < 3; ++i) {
    record["frames"].push_back({i * 40, i * 40, 2, 0, 0, i == 2 ? 1 : 0, 0, 0, 111, -1000, 0, 1000, 0, 0, 327680, -1, -1});
  }
  return record;
}

TEST(Replay, AcceptsARecordAndEmbedsItEscaped) {
  const json record = small_record();
  EXPECT_NO_THROW(check_match_record(record, "r.json"));
  const std::string html = render_replay(record, "r.json");
  EXPECT_EQ(html.find("<b>mrb</b>"), std::string::npos);
  EXPECT_NE(html.find("teamtune replay · &lt;b&gt;mrb&lt;/b&gt; – chaser · seed 3"), std::string::npos);
  EXPECT_NE(html.find("id=\"record-data\""), std::string::npos);
  EXPECT_NE(html.find("default-src 'none'"), std::string::npos);
}

void expect_refused(const json& record, const std::string& message) {
  try {
    check_match_record(record, "r.json");
    FAIL() << "expected: " << message;
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("r.json: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(Replay, RefusesWhatItCannotPlay) {
  json record = small_record();
  record["version"] = 2;
  expect_refused(record, "version = 2: this teamtune plays match records up to version 1");
  record = small_record();
  record["format"] = "something-else";
  expect_refused(record, "format = \"something-else\": must be \"teamtune-match-record\"");
  record = small_record();
  record["frames"][1].erase(record["frames"][1].begin());
  expect_refused(record, "frames[1]: must be an array of 17 integers");
  record = small_record();
  record.erase("situations");
  expect_refused(record, "situations: missing");
  // codes that name nothing the record lists (a play mode of 999 or -5 was accepted)
  for (const int mode : {999, -5, 3}) {
    record = small_record();
    record["frames"][1][2] = mode;
    expect_refused(record, "frames[1][2] = " + std::to_string(mode) + ": must be a play mode of 'modes' (0..2)");
  }
  record = small_record();
  record["frames"][0][5] = -1;
  expect_refused(record, "frames[0][5] = -1: must be a score");
  record = small_record();
  record["frames"][2][13] = 1;
  expect_refused(record, "frames[2][13] = 1: must be a situation of 'situations', or -1 (-1..0)");
  record = small_record();
  record["frames"][2][14] = 7;
  expect_refused(record, "frames[2][14] = 7: must be a team action of 'team_actions', or -1");
  expect_refused(json::array(), "must be a JSON object");
}

TEST(Replay, ReadsFilesAndNamesTheirProblems) {
  const db::testing::TempDir directory;
  const std::filesystem::path file = directory / "record.json";
  std::ofstream(file) << "{\"format\": ";
  try {
    read_match_record(file);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("record.json: format: not valid JSON (byte "), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_match_record(directory / "missing.json"), std::invalid_argument);
  EXPECT_THROW(read_match_record(directory.path()), std::invalid_argument);
  std::ofstream(file, std::ios::trunc) << small_record().dump();
  EXPECT_EQ(read_match_record(file), small_record());
  // a JSON file that is no record: the whole path and the key at fault
  json other = small_record();
  other.erase("players_per_team");
  std::ofstream(file, std::ios::trunc) << other.dump();
  try {
    read_match_record(file);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": players_per_team: missing (not a teamtune match record?)");
  }
}

}  // namespace
}  // namespace teamtune::reports
