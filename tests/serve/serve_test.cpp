// teamtune serve: the live figures, and the real server on loopback answering a real
// trial database (the report's fixture runs, one of them named like an XSS attempt) while
// a writer adds trials to it.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "base/text.h"
#include "db/reader.h"
#include "db/writer.h"
#include "evaluator/weights.h"
#include "serve/live.h"
#include "serve/report_cache.h"
#include "serve/server.h"
#include "tests/app/cli.h"
#include "tests/reports/fixture_database.h"
#include "tests/serve/gunzip.h"

// last: it brings <resolv.h>, whose _res macro would rename a parameter of Eigen's
#include <httplib.h>

namespace teamtune::serve {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- live figures ----

db::RunSummary running_run(const std::string& started_at) {
  db::RunSummary run;
  run.id = 1;
  run.name = "r";
  run.status = db::RunStatus::kRunning;
  run.started_at = started_at;
  return run;
}

TEST(LiveFigures, ReadsTheStoredTimes) {
  EXPECT_DOUBLE_EQ(epoch_seconds("2026-12-14T17:21:04Z"), 1797268864.0);
  EXPECT_DOUBLE_EQ(epoch_seconds("2026-12-14T17:21:04.250Z"), 1797268864.25);
  for (const char* bad : {"", "2026-12-14 17:21:04Z", "2026-12-14T17:21:04", "2026-02-30T00:00:00Z",
                          "2026-12-14T25:00:00Z", "2026-12-14T17:21:04.5Zx"}) {
    EXPECT_THROW(epoch_seconds(bad), std::invalid_argument) << bad;
  }
}

TEST(LiveFigures, ARunningRunWithoutATrialForLongIsStale) {
  const double start = epoch_seconds("2026-12-14T10:00:00Z");
  db::RunActivity activity;
  activity.session_start = "2026-12-14T10:00:00Z";
  // no trial 9 minutes after the start: running; 11 minutes: stale (the floor is 10)
  EXPECT_EQ(live_figures(running_run("2026-12-14T10:00:00Z"), activity, nullptr, start + 540).state, "running");
  EXPECT_EQ(live_figures(running_run("2026-12-14T10:00:00Z"), activity, nullptr, start + 660).state, "stale");
  // trials 5 minutes apart (a slow run): stale only after 3 x 5 minutes without one
  activity.trials = 2;
  activity.latest = {{1, "2026-12-14T10:05:00Z"}, {2, "2026-12-14T10:10:00Z"}};
  const LiveFigures slow = live_figures(running_run("2026-12-14T10:00:00Z"), activity, nullptr, start + 600 + 840);
  EXPECT_EQ(slow.state, "running");
  EXPECT_DOUBLE_EQ(slow.stale_after_seconds, 900);
  EXPECT_DOUBLE_EQ(slow.age_seconds, 840);
  EXPECT_EQ(live_figures(running_run("2026-12-14T10:00:00Z"), activity, nullptr, start + 600 + 960).state, "stale");
  // a resume starts a new session: its age counts from the resume, not the last trial
  activity.session_start = "2026-12-14T12:00:00Z";
  EXPECT_EQ(live_figures(running_run("2026-12-14T10:00:00Z"), activity, nullptr, start + 7200 + 60).state, "running");
}

TEST(LiveFigures, TheEtaIsTheFirstStoppingRuleToBeMet) {
  db::RunActivity activity;
  activity.session_start = "2026-12-14T10:00:00Z";
  activity.trials = 10;
  activity.matches = 160;
  activity.trial_seconds = 100;  // 1.6 matches/s, 10 s per trial
  activity.latest = {{10, "2026-12-14T10:01:40Z"}};
  tuner::RunConfig config;
  config.stopping.max_evals = 50;        // 40 trials more: 400 s
  config.stopping.max_matches = 640;     // 480 matches more: 300 s
  config.stopping.max_time_seconds = 3600;
  const double now = epoch_seconds("2026-12-14T10:02:00Z");
  LiveFigures live = live_figures(running_run("2026-12-14T10:00:00Z"), activity, &config, now);
  EXPECT_EQ(live.state, "running");
  ASSERT_TRUE(live.matches_per_second);
  EXPECT_DOUBLE_EQ(*live.matches_per_second, 1.6);
  ASSERT_TRUE(live.eta_seconds);
  EXPECT_DOUBLE_EQ(*live.eta_seconds, 300);
  EXPECT_EQ(*live.eta_rule, "max_matches");
  config.stopping.max_time_seconds = 200;  // 100 s of trial time left
  live = live_figures(running_run("2026-12-14T10:00:00Z"), activity, &config, now);
  EXPECT_DOUBLE_EQ(*live.eta_seconds, 100);
  EXPECT_EQ(*live.eta_rule, "max_time");
  // a run that is not running has no ETA, and a config that could not be read gives none
  db::RunSummary finished = running_run("2026-12-14T10:00:00Z");
  finished.status = db::RunStatus::kFinished;
  EXPECT_FALSE(live_figures(finished, activity, &config, now).eta_seconds);
  EXPECT_EQ(live_figures(finished, activity, &config, now).state, "finished");
  EXPECT_FALSE(live_figures(running_run("2026-12-14T10:00:00Z"), activity, nullptr, now).eta_seconds);
}

// ---- the server ----

class ServeTest : public ::testing::Test {
 protected:
  ServeTest() { replays_.worker_command = {TEAMTUNE_BINARY, "worker"}; }
  void SetUp() override {
    directory_ = fs::path(::testing::TempDir()) / ("serve_test_" + std::to_string(::getpid()));
    fs::remove_all(directory_);
    fs::create_directories(directory_);
    db_ = directory_ / "fixture.db";
    reports::testing::FixtureOptions fixture;
    fixture.trials = 40;
    fixture.second_trials = 10;
    reports::testing::write_fixture_database(db_, fixture);
    ServeOptions options;
    options.db = db_;
    options.port = 0;
    options.replays = replays_;
    server_ = std::make_unique<Server>(options);
    port_ = server_->bind();
    thread_ = std::thread([this] { server_->run(); });
  }
  void TearDown() override {
    if (server_) {
      server_->stop();
      thread_.join();
    }
    fs::remove_all(directory_);
  }

  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_connection_timeout(5);
    c.set_read_timeout(20);
    return c;
  }
  json get_json(const std::string& path, int expected_status = 200) const {
    const httplib::Result result = client().Get(path);
    EXPECT_TRUE(result) << path;
    if (!result) return nullptr;
    EXPECT_EQ(result->status, expected_status) << path << ": " << result->body;
    EXPECT_EQ(result->get_header_value("Content-Type"), "application/json") << path;
    return json::parse(result->body);
  }
  std::int64_t run_id(const std::string& name) const {
    const json list = get_json("/api/runs");
    for (const json& run : list["runs"]) {
      if (run["name"] == name) return run["id"].get<std::int64_t>();
    }
    ADD_FAILURE() << "no run " << name;
    return 0;
  }

  // the trial whose matches the replay tests watch
  std::int64_t best_trial() const { return *db::Reader(db_).find_run("overnight")->best_trial_id; }
  std::string replay_api(int match) const {
    return "/api/trials/" + std::to_string(best_trial()) + "/matches/" + std::to_string(match) + "/replay";
  }
  // asks for the replay until it is no longer queued or running
  json replay_until_finished(int match) const {
    for (int i = 0; i < 600; ++i) {
      const json state = get_json(replay_api(match));
      if (state["state"] != "queued" && state["state"] != "running") return state;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ADD_FAILURE() << "the replay of match " << match << " did not finish within 60 s";
    return nullptr;
  }

  ReplayOptions replays_;
  fs::path directory_;
  fs::path db_;
  std::unique_ptr<Server> server_;
  int port_ = 0;
  std::thread thread_;
};

TEST_F(ServeTest, ListsTheRunsAsStored) {
  const json list = get_json("/api/runs");
  ASSERT_EQ(list["runs"].size(), 2U);
  const db::Reader reader(db_);
  const std::vector<db::RunSummary> stored = reader.runs();
  for (std::size_t i = 0; i < stored.size(); ++i) {
    const json& run = list["runs"][i];
    EXPECT_EQ(run["id"], stored[i].id);
    EXPECT_EQ(run["name"], stored[i].name);
    EXPECT_EQ(run["trials"], stored[i].trial_count);
    EXPECT_EQ(run["failed"], stored[i].failed_count);
    EXPECT_EQ(run["best_trial_id"], *stored[i].best_trial_id);
    EXPECT_EQ(run["matches"], reader.activity(stored[i].id).matches);
  }
  // the fixture's first run is finished, the second interrupted
  EXPECT_EQ(list["runs"][0]["state"], "finished");
  EXPECT_EQ(list["runs"][1]["name"], reports::testing::kXssRunName);
  EXPECT_EQ(list["runs"][1]["status"], "interrupted");
  // a run's own row is its row of the list (but for the age, a moment later)
  json row = get_json("/api/runs/" + std::to_string(stored[0].id) + "/activity");
  json listed = list["runs"][0];
  EXPECT_GE(row["age_seconds"].get<double>(), listed["age_seconds"].get<double>());
  row.erase("age_seconds");
  listed.erase("age_seconds");
  EXPECT_EQ(row, listed);
}

TEST_F(ServeTest, ServesARunsReportWithItsLiveScript) {
  const std::int64_t id = run_id("overnight");
  const httplib::Result page = client().Get("/runs/" + std::to_string(id));
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("id=\"report-data\""), std::string::npos);
  EXPECT_NE(page->body.find("id=\"live\" data-run=\"" + std::to_string(id) + "\""), std::string::npos);
  EXPECT_NE(page->body.find("teamtuneLive"), std::string::npos);
  // its policy allows requests to this server alone
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("connect-src 'self'"), std::string::npos);
  EXPECT_NE(page->body.find("connect-src 'self'"), std::string::npos);
  const json data = get_json("/api/runs/" + std::to_string(id));
  ASSERT_EQ(data["runs"].size(), 1U);
  EXPECT_EQ(data["runs"][0]["name"], "overnight");
}

// A run's page data is computed once per change of the run and kept: asked again, it is
// the same text (down to the time it was written); any change stored since — a trial, an
// event, the status — is in the next answer.
TEST_F(ServeTest, KeptRunDataFollowsEveryChangeOfTheRun) {
  const std::int64_t id = run_id("overnight");
  const std::string path = "/api/runs/" + std::to_string(id);
  const httplib::Result first = client().Get(path);
  ASSERT_TRUE(first);
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));  // a later "written" if computed again
  const httplib::Result again = client().Get(path);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->body, first->body);
  const json before = json::parse(first->body)["runs"][0];
  const std::size_t events = before["events"].size();
  {
    db::Writer writer(db_, db::Durability::kProcessCrashSafe);
    db::TrialRecord record;
    record.number = static_cast<int>(db::Reader(db_).find_run("overnight")->trial_count) + 1;
    record.params = db::Reader(db_).trial(best_trial())->params;
    record.status = db::TrialStatus::kFailed;
    record.failure_reason = "a trial stored while the page was kept";
    writer.record_trial(id, record);
  }
  const json with_trial = get_json(path)["runs"][0];
  EXPECT_EQ(with_trial["summary"]["trials"], before["summary"]["trials"].get<int>() + 1);
  EXPECT_EQ(with_trial["summary"]["failed_trials"], before["summary"]["failed_trials"].get<int>() + 1);
  {
    db::Writer writer(db_, db::Durability::kProcessCrashSafe);
    writer.record_event(id, "interrupted", "{}");
  }
  EXPECT_EQ(get_json(path)["runs"][0]["events"].size(), events + 1);
  {
    db::Writer writer(db_, db::Durability::kProcessCrashSafe);
    writer.set_run_status(id, db::RunStatus::kFinished);
  }
  EXPECT_EQ(get_json(path)["runs"][0]["status"], "finished");
}

TEST_F(ServeTest, ComparesRunsSideBySide) {
  const std::string both = std::to_string(run_id("overnight")) + "," + std::to_string(run_id(reports::testing::kXssRunName));
  const httplib::Result page = client().Get("/compare?runs=" + both);
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("id=\"compare\""), std::string::npos);  // the report's comparison section
  EXPECT_EQ(page->body.find(reports::testing::kXssRunName), std::string::npos);
  const struct {
    std::string query;
    int status;
  } bad[] = {{"", 400}, {"?runs=", 400}, {"?runs=1", 400}, {"?runs=1,1", 400}, {"?runs=1,x", 400},
             {"?runs=1,,2", 400}, {"?runs=1,999", 404}, {"?runs=1,2,3,4,5,6,7,8,9,10,11,12,13", 400}};
  for (const auto& b : bad) {
    const httplib::Result result = client().Get("/compare" + b.query);
    ASSERT_TRUE(result) << b.query;
    EXPECT_EQ(result->status, b.status) << b.query << ": " << result->body;
  }
}

// What a browser offers (gzip, deflate, br, zstd) gets the server's own gzip, never
// httplib's Brotli; what the client does not take, it does not get; either way the same
// bytes once decoded.
TEST_F(ServeTest, SendsGzipToClientsThatTakeItAndThePlainTextOtherwise) {
  const std::string run = std::to_string(run_id("overnight"));
  const std::string trial = std::to_string(best_trial());
  // two run pages: they share the compressed end of the page
  const std::string other_run = std::to_string(run_id(reports::testing::kXssRunName));
  for (const std::string& path : std::vector<std::string>{"/runs/" + run, "/api/runs/" + run, "/runs/" + other_run, "/",
                                                          "/trials/" + trial, "/trials/" + trial + "/weights.json"}) {
    const auto get = [&](const std::string& accept) {
      httplib::Client c = client();
      c.set_decompress(false);
      const httplib::Result result = c.Get(path, {{"Accept-Encoding", accept}});
      if (!result) {
        ADD_FAILURE() << path << ": no answer";
        return httplib::Response{};
      }
      EXPECT_EQ(result->status, 200) << path;
      EXPECT_EQ(result->get_header_value("Vary"), "Accept-Encoding") << path;
      return *result;
    };
    const httplib::Response plain = get("identity");
    EXPECT_EQ(plain.get_header_value("Content-Encoding"), "") << path;
    ASSERT_GT(plain.body.size(), 1024U) << path;
    for (const char* accept : {"gzip, deflate, br, zstd", "br;q=1, gzip;q=0.5"}) {
      const httplib::Response gzipped = get(accept);
      EXPECT_EQ(gzipped.get_header_value("Content-Encoding"), "gzip") << path << " " << accept;
      EXPECT_LT(gzipped.body.size(), plain.body.size()) << path;
      EXPECT_EQ(testing::gunzip(gzipped.body), plain.body) << path << " " << accept;
      EXPECT_EQ(gzipped.get_header_value("Content-Length"), std::to_string(gzipped.body.size())) << path;
    }
    for (const char* refused : {"br", "gzip;q=0, br"}) {
      const httplib::Response other = get(refused);
      EXPECT_EQ(other.get_header_value("Content-Encoding"), "") << path << " " << refused;
      EXPECT_EQ(other.body, plain.body) << path << " " << refused;
    }
  }
  // a poll's few hundred bytes are not worth compressing
  httplib::Client c = client();
  c.set_decompress(false);
  const httplib::Result activity = c.Get("/api/runs/" + run + "/activity", {{"Accept-Encoding", "gzip"}});
  ASSERT_TRUE(activity);
  EXPECT_LT(activity->body.size(), 1024U);
  EXPECT_EQ(activity->get_header_value("Content-Encoding"), "");
  EXPECT_NO_THROW(json::parse(activity->body));
}

TEST_F(ServeTest, ARunNameIsTextEverywhere) {
  const std::int64_t id = run_id(reports::testing::kXssRunName);
  // the pages never hold it as markup; the runs page sets it as text from the JSON
  for (const std::string& path : std::vector<std::string>{"/", "/runs/" + std::to_string(id)}) {
    const httplib::Result result = client().Get(path);
    ASSERT_TRUE(result);
    EXPECT_EQ(result->status, 200) << path;
    EXPECT_EQ(result->body.find(reports::testing::kXssRunName), std::string::npos) << path;
  }
  const httplib::Result page = client().Get("/runs/" + std::to_string(id));
  EXPECT_NE(page->body.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  // the JSON gives it back exactly, as JSON (never sniffed as a page)
  EXPECT_EQ(get_json("/api/runs/" + std::to_string(id) + "/activity")["name"], reports::testing::kXssRunName);
  EXPECT_EQ(get_json("/api/runs/" + std::to_string(id))["runs"][0]["name"], reports::testing::kXssRunName);
  EXPECT_EQ(client().Get("/api/runs")->get_header_value("X-Content-Type-Options"), "nosniff");
}

TEST_F(ServeTest, ATrialItsMatchesAndItsWeightsFile) {
  const db::Reader reader(db_);
  const db::RunSummary run = *reader.find_run("overnight");
  const db::TrialDetail stored = *reader.trial(*run.best_trial_id);
  const json trial = get_json("/api/trials/" + std::to_string(stored.summary.id));
  EXPECT_EQ(trial["number"], stored.summary.number);
  EXPECT_EQ(trial["objective"], *stored.summary.objective);
  ASSERT_EQ(trial["matches"].size(), stored.matches.size());
  EXPECT_EQ(trial["matches"][0]["seed"], stored.matches[0].seed);
  EXPECT_EQ(trial["matches"][0]["state_hash"], base::hash_hex(stored.matches[0].state_hash));
  EXPECT_EQ(trial["params"].size(), stored.params.size());
  const httplib::Result page = client().Get("/trials/" + std::to_string(stored.summary.id));
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find(base::hash_hex(stored.matches[0].state_hash)), std::string::npos);
  // the weights file is one `match --left` and `tune --start` read, with the stored weights
  const httplib::Result file = client().Get("/trials/" + std::to_string(stored.summary.id) + "/weights.json");
  ASSERT_TRUE(file);
  EXPECT_EQ(file->status, 200);
  EXPECT_NE(file->get_header_value("Content-Disposition").find("attachment"), std::string::npos);
  const evaluator::Weights weights = evaluator::Weights::from_json(json::parse(file->body), "served file");
  for (const db::TrialParam& p : stored.params) {
    EXPECT_DOUBLE_EQ(weights.get(*evaluator::situation_from_name(p.situation), *evaluator::goal_from_name(p.goal)), p.value)
        << p.situation << "." << p.goal;
  }
}

TEST_F(ServeTest, RefusesWhatItDoesNotServe) {
  EXPECT_EQ(get_json("/api/runs/999", 404)["error"], "no run with id 999");
  EXPECT_EQ(get_json("/api/trials/0", 404)["error"], "no trial with id 0");
  get_json("/api/trials/123456789012345678", 404);
  get_json("/api/nothing", 404);
  for (const char* path : {"/nothing", "/runs/abc", "/runs/1234567890123456789012", "/runs/-1", "/runs/1x",
                                 "/trials/1/weights.json/..", "/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd",
                                 "/runs/1/../../../etc/passwd", "/web/report.js", "/..%2f..%2fetc%2fpasswd"}) {
    const httplib::Result result = client().Get(path);
    ASSERT_TRUE(result) << path;
    EXPECT_GE(result->status, 400) << path;
    EXPECT_LT(result->status, 500) << path;
    EXPECT_EQ(result->body.find("root:"), std::string::npos) << path;
  }
  const httplib::Result long_query = client().Get("/api/runs?" + std::string(10000, 'x'));
  ASSERT_TRUE(long_query);
  EXPECT_EQ(long_query->status, 414);
  for (const char* method : {"POST", "PUT", "PATCH", "DELETE"}) {
    httplib::Request request;
    request.method = method;
    request.path = "/api/runs";
    const httplib::Result result = client().send(request);
    ASSERT_TRUE(result) << method;
    EXPECT_EQ(result->status, 405) << method;
  }
}

TEST_F(ServeTest, DamagedStoredStatisticsAreNamedNotServed) {
  const db::Reader reader(db_);
  const std::int64_t trial = *reader.find_run("overnight")->best_trial_id;
  // valid JSON to SQLite (its CHECK), refused by teamtune's one parser: a key given twice
  const std::string update = "sqlite3 " + db_.string() + " \"UPDATE matches SET stats_json = '{\\\"a\\\": 1, \\\"a\\\": 2}' "
                             "WHERE trial_id = " + std::to_string(trial) + " AND position = 2\"";
  ASSERT_EQ(std::system(update.c_str()), 0) << update;
  const json error = get_json("/api/trials/" + std::to_string(trial), 503);
  EXPECT_NE(error["error"].get<std::string>().find("trial " + std::to_string(trial) + " match 2 stats_json"),
            std::string::npos) << error;
  EXPECT_EQ(get_json("/api/runs")["runs"].size(), 2U);  // the rest is served as before
}

TEST_F(ServeTest, NeverWritesTheDatabase) {
  const auto bytes = [this] {
    std::ifstream in(db_, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string before = bytes();
  const json list = get_json("/api/runs");
  for (const json& run : list["runs"]) {
    const std::string id = std::to_string(run["id"].get<std::int64_t>());
    for (const std::string& path : std::vector<std::string>{"/runs/" + id, "/api/runs/" + id, "/api/runs/" + id + "/activity"}) {
      EXPECT_EQ(client().Get(path)->status, 200) << path;
    }
  }
  EXPECT_EQ(bytes(), before);
}

TEST_F(ServeTest, SaysSoWhenTheDatabaseIsReplacedAndRecovers) {
  const fs::path kept = directory_ / "kept.db";
  fs::rename(db_, kept);
  { std::ofstream(db_) << "not a database\n"; }
  const json error = get_json("/api/runs", 503);
  EXPECT_NE(error["error"].get<std::string>().find(db_.string()), std::string::npos) << error;
  EXPECT_EQ(client().Get("/")->status, 200);  // the page itself, which then shows the error
  fs::remove(db_);
  fs::rename(kept, db_);
  EXPECT_EQ(get_json("/api/runs")["runs"].size(), 2U);
}

// Many clients at once while a writer stores trials: every request answered, the writer
// never sees a lock error, and the new trials appear.
TEST_F(ServeTest, AFloodOfRequestsWhileAWriterStoresTrials) {
  std::atomic<bool> writing{true};
  std::string writer_error;
  int written = 0;
  std::thread writer([&] {
    try {
      db::Writer w(db_, db::Durability::kProcessCrashSafe);
      while (writing && written < 40) {
        reports::testing::write_run(w, "live-" + std::to_string(written), "LN_COBYLA", 5, 4, 0, 100 + written);
        ++written;
      }
    } catch (const std::exception& e) {
      writer_error = e.what();
    }
  });
  std::atomic<int> answered{0};
  std::atomic<int> failed{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 32; ++c) {
    clients.emplace_back([&, c] {
      for (int r = 0; r < 12; ++r) {
        const httplib::Result result = client().Get(r % 3 == 0 ? "/" : (c % 2 == 0 ? "/api/runs" : "/api/runs/1/activity"));
        (result && result->status == 200 ? answered : failed) += 1;
      }
    });
  }
  for (std::thread& t : clients) t.join();
  writing = false;
  writer.join();
  EXPECT_EQ(writer_error, "");
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(answered, 32 * 12);
  EXPECT_EQ(get_json("/api/runs")["runs"].size(), 2U + static_cast<std::size_t>(written));
}

// The fixture's stored matches were never played (their scores and hashes are made up):
// played again, each differs, and the server says so instead of hiding it.
// The same against a real `teamtune tune` process: it must end its run as it would
// alone (exit 0, no lock error) while 16 clients flood the server, their count bounded.
TEST_F(ServeTest, AFloodOfRequestsWhileARealTuneWritesTrials) {
  std::atomic<bool> tuning{true};
  app::testing::CommandOutput tune;
  std::thread tuner([&] {
    tune = app::testing::teamtune("tune --db " + db_.string() +
                                  " --run flooded --algorithm LN_COBYLA --situations ours_attack"
                                  " --goals shot_chance,possession --opponents chaser --matches 2 --half-seconds 2"
                                  " --workers 1 --max-evals 12 --validation-matches 0 --quiet");
    tuning = false;
  });
  std::atomic<int> answered{0};
  std::atomic<int> failed{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < 16; ++c) {
    clients.emplace_back([&, c] {
      const std::vector<std::string> paths{"/", "/api/runs", "/api/runs/1/activity", "/runs/1"};
      for (int r = 0; r < 200 && tuning; ++r) {
        const httplib::Result result = client().Get(paths[static_cast<std::size_t>(c + r) % paths.size()]);
        (result && result->status == 200 ? answered : failed) += 1;
      }
    });
  }
  for (std::thread& t : clients) t.join();
  tuner.join();
  EXPECT_EQ(tune.exit_code, 0) << tune.err;
  EXPECT_EQ(tune.err.find("lock"), std::string::npos) << tune.err;
  EXPECT_EQ(failed, 0);
  EXPECT_GT(answered, 16);
  const auto run = db::Reader(db_).find_run("flooded");
  ASSERT_TRUE(run);
  EXPECT_EQ(run->trial_count, 12);
  EXPECT_EQ(get_json("/api/runs/" + std::to_string(run->id) + "/activity")["trials"], 12);
}

// A client that sends its request a byte every 100 ms, each within the read timeout, on a
// socket of its own; returns how long the server kept the connection (or `give_up` when
// it never closed it).
std::chrono::duration<double> trickle(int port, std::chrono::duration<double> give_up) {
  const int sock = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const auto start = std::chrono::steady_clock::now();
  if (::connect(sock, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
    ::close(sock);
    return std::chrono::duration<double>(0);
  }
  const std::string request = "GET /api/runs HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + std::string(1000, 'a') + "\r\n\r\n";
  for (const char byte : request) {
    if (std::chrono::steady_clock::now() - start > give_up) break;
    pollfd closed{sock, POLLIN, 0};
    if (::poll(&closed, 1, 0) > 0 || ::send(sock, &byte, 1, MSG_NOSIGNAL) != 1) {
      ::close(sock);
      return std::chrono::steady_clock::now() - start;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::close(sock);
  return give_up;
}

// Eight trickling clients held every thread of the default --threads: ordinary requests
// timed out. Now each loses its connection at the request deadline (5 s), and the others
// are answered meanwhile, by the threads beyond --threads that read requests.
TEST_F(ServeTest, TricklingClientsLoseTheirConnectionAndOthersAreAnswered) {
  constexpr int kTricklers = 12;  // more than the default 8 threads
  std::vector<std::chrono::duration<double>> kept(kTricklers);
  std::vector<std::thread> tricklers;
  for (int i = 0; i < kTricklers; ++i) {
    tricklers.emplace_back([&, i] { kept[static_cast<std::size_t>(i)] = trickle(port_, std::chrono::seconds(15)); });
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  for (int i = 0; i < 3; ++i) {
    httplib::Client ordinary("127.0.0.1", port_);
    ordinary.set_connection_timeout(3);
    ordinary.set_read_timeout(3);
    const httplib::Result result = ordinary.Get("/api/runs");
    ASSERT_TRUE(result) << "request " << i << ": " << httplib::to_string(result.error());
    EXPECT_EQ(result->status, 200);
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
  for (std::thread& t : tricklers) t.join();
  for (const auto& seconds : kept) {
    EXPECT_GT(seconds.count(), 4.0);   // the deadline, not sooner
    EXPECT_LT(seconds.count(), 10.0);  // and not never
  }
}

// One range, within the body, or 416: 800 overlapping ranges were honoured (800 MB for a
// 7 KB request) and a range past the end was read past the body.
TEST_F(ServeTest, RangesAreOneAtATimeAndNeverPastTheBody) {
  // a body that stays the same from one request to the next (/api/runs says the time)
  const std::string weights = "/trials/" + std::to_string(best_trial()) + "/weights.json";
  const std::string body = client().Get(weights)->body;
  ASSERT_GT(body.size(), 100U);
  const auto ranged = [&](const std::string& range) { return client().Get(weights, httplib::Headers{{"Range", range}}); };
  const httplib::Result first = ranged("bytes=0-9");
  ASSERT_TRUE(first);
  EXPECT_EQ(first->status, 206);
  EXPECT_EQ(first->body, body.substr(0, 10));
  EXPECT_EQ(first->get_header_value("Content-Range"), "bytes 0-9/" + std::to_string(body.size()));
  const httplib::Result clamped = ranged("bytes=5-999999");
  ASSERT_TRUE(clamped);
  EXPECT_EQ(clamped->status, 206);
  EXPECT_EQ(clamped->body, body.substr(5));
  EXPECT_EQ(clamped->get_header_value("Content-Range"),
            "bytes 5-" + std::to_string(body.size() - 1) + "/" + std::to_string(body.size()));
  const httplib::Result tail = ranged("bytes=-4");
  ASSERT_TRUE(tail);
  EXPECT_EQ(tail->body, body.substr(body.size() - 4));
  std::string many = "bytes=0-999999";
  for (int i = 1; i < 800; ++i) many += ",0-999999";
  for (const std::string& refused : {many, std::string("bytes=0-1,5-6"), std::string("bytes=999999-")}) {
    const httplib::Result result = ranged(refused);
    ASSERT_TRUE(result) << refused.substr(0, 40);
    EXPECT_EQ(result->status, 416) << refused.substr(0, 40);
    EXPECT_EQ(result->get_header_value("Content-Range"), "bytes */" + std::to_string(body.size()));
    EXPECT_LT(result->body.size(), 200U);
  }
}

// A trial without its weights: 500 "internal error: map::at" before; now the reason.
TEST_F(ServeTest, ATrialWithoutItsWeightsIsNamedNotAnInternalError) {
  const std::int64_t trial = best_trial();
  const std::string remove = "sqlite3 " + db_.string() + " \"DELETE FROM trial_params WHERE trial_id = " +
                             std::to_string(trial) + "\"";
  ASSERT_EQ(std::system(remove.c_str()), 0) << remove;
  const std::int64_t run = run_id("overnight");
  const json error = get_json("/api/runs/" + std::to_string(run), 503);
  EXPECT_NE(error["error"].get<std::string>().find("trial " + std::to_string(trial) + ": weight "), std::string::npos)
      << error;
  EXPECT_NE(error["error"].get<std::string>().find(" is not stored"), std::string::npos) << error;
  const httplib::Result page = client().Get("/runs/" + std::to_string(run));
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 503);
  EXPECT_NE(page->body.find(" is not stored"), std::string::npos) << page->body;
  EXPECT_EQ(get_json("/api/runs")["runs"].size(), 2U);  // the rest is served as before
}

TEST_F(ServeTest, AReplayIsPlayedAgainAndAMismatchIsShown) {
  const db::TrialDetail stored = *db::Reader(db_).trial(best_trial());
  const std::string match = "/trials/" + std::to_string(stored.summary.id) + "/matches/1";
  // not played yet: the viewer's address sends to the match's page, which asks for it
  const httplib::Result early = client().Get(match + "/replay");
  ASSERT_TRUE(early);
  EXPECT_EQ(early->status, 303);
  EXPECT_EQ(early->get_header_value("Location"), match);
  const httplib::Result watch = client().Get(match);
  ASSERT_TRUE(watch);
  EXPECT_EQ(watch->status, 200);
  EXPECT_NE(watch->body.find("data-api=\"/api" + match + "/replay\""), std::string::npos);

  const json done = replay_until_finished(1);
  ASSERT_EQ(done["state"], "done") << done;
  EXPECT_EQ(done["identical"], false);
  const std::string difference = done["difference"].get<std::string>();
  EXPECT_NE(difference.find("stored " + std::to_string(stored.matches[0].goals_for) + "-" +
                            std::to_string(stored.matches[0].goals_against) + " hash " +
                            base::hash_hex(stored.matches[0].state_hash)),
            std::string::npos) << difference;
  EXPECT_NE(difference.find("now " + std::to_string(done["replayed"]["goals_for"].get<int>()) + "-"), std::string::npos);
  EXPECT_EQ(done["page"], match + "/replay");
  const httplib::Result page = client().Get(match + "/replay");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<div class=\"banner differs\" id=\"banner\">"), std::string::npos);
  EXPECT_NE(page->body.find("it differs from the stored match"), std::string::npos);
  EXPECT_NE(page->body.find("id=\"record-data\""), std::string::npos);
  // asked again, the kept replay answers at once with the same result
  EXPECT_EQ(get_json(replay_api(1)), done);
}

TEST_F(ServeTest, RefusesMatchesThatAreNotStored) {
  const std::string trial = "/trials/" + std::to_string(best_trial());
  const std::size_t matches = db::Reader(db_).trial(best_trial())->matches.size();
  EXPECT_EQ(get_json("/api" + trial + "/matches/" + std::to_string(matches + 1) + "/replay", 404)["error"],
            "trial " + std::to_string(best_trial()) + " has " + std::to_string(matches) + " stored matches, no match " +
                std::to_string(matches + 1));
  get_json("/api" + trial + "/matches/0/replay", 404);
  EXPECT_EQ(get_json("/api/trials/999999/matches/1/replay", 404)["error"], "no trial with id 999999");
  for (const std::string& path : {trial + "/matches/0", trial + "/matches/1234567", trial + "/matches/x", trial + "/matches/-1",
                                 trial + "/matches/1/replay/..", std::string("/trials/999999/matches/1")}) {
    const httplib::Result result = client().Get(path);
    ASSERT_TRUE(result) << path;
    EXPECT_EQ(result->status, 404) << path;
  }
}

// A worker that never answers the replay of seed 1000 (match 1 of the fixture's trials):
// one replay plays at a time, one more waits, a third is refused without being queued,
// and stopping the server abandons the one in flight.
class ReplayQueueTest : public ServeTest {
 protected:
  ReplayQueueTest() {
    replays_.worker_command = {TEAMTUNE_FAULT_WORKER, "--hang", "1000", "--error", "1001"};
    replays_.waiting = 1;
  }
};

TEST_F(ReplayQueueTest, PlaysAtMostNAtOnceQueuesAFewAndRefusesMore) {
  const db::TrialDetail stored = *db::Reader(db_).trial(best_trial());
  ASSERT_EQ(stored.matches[0].seed, 1000U);
  ASSERT_EQ(stored.matches[4].seed, 1001U);
  ASSERT_EQ(stored.matches[8].seed, 1002U);
  EXPECT_EQ(get_json(replay_api(1))["state"], "queued");
  for (int i = 0; i < 100 && get_json(replay_api(1))["state"] != "running"; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(get_json(replay_api(1))["state"], "running");
  EXPECT_EQ(get_json(replay_api(5)), (json{{"trial", best_trial()}, {"match", 5}, {"state", "queued"}, {"ahead", 0}}));
  const json refused = get_json(replay_api(9), 503);
  EXPECT_EQ(refused["error"], "1 replays playing and 1 waiting, the most this server takes; ask again later");
  EXPECT_EQ(get_json(replay_api(5))["state"], "queued");  // the refusal queued nothing
  const auto started = std::chrono::steady_clock::now();
  server_->stop();
  thread_.join();
  server_.reset();  // abandons the hanging replay: its worker is killed
  EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds(10));
}

TEST_F(ReplayQueueTest, AFailedReplayIsReportedOnceThenTriedAgain) {
  // seed 1001 (match 5): the worker answers with an error, twice (the retry on a fresh worker)
  const json failed = replay_until_finished(5);
  ASSERT_EQ(failed["state"], "failed") << failed;
  EXPECT_NE(failed["error"].get<std::string>().find("injected error"), std::string::npos) << failed;
  const httplib::Result page = client().Get("/trials/" + std::to_string(best_trial()) + "/matches/5/replay");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 303);  // no viewer of a failed replay
  EXPECT_NE(get_json(replay_api(5))["state"], "failed");  // asked again: a new attempt
}

// A live run's data is computed again only once its cost times the factor has passed; a
// run that stopped running is current at once.
TEST(ReportCacheTest, ALiveRunIsComputedAgainOnlyEverySoOften) {
  const fs::path directory = fs::path(::testing::TempDir()) / ("report_cache_test_" + std::to_string(::getpid()));
  fs::remove_all(directory);
  fs::create_directories(directory);
  const fs::path file = directory / "fixture.db";
  reports::testing::FixtureOptions fixture;
  fixture.trials = 30;
  fixture.second_trials = 0;
  reports::testing::write_fixture_database(file, fixture);
  const auto current = [&file] { return *db::Reader(file).find_run("overnight"); };
  {
    db::Writer writer(file, db::Durability::kProcessCrashSafe);
    writer.set_run_status(current().id, db::RunStatus::kRunning);  // as if its tune went on
  }
  const auto add_trial = [&] {
    db::Writer writer(file, db::Durability::kProcessCrashSafe);
    db::TrialRecord record;
    record.number = current().trial_count + 1;
    record.params = db::Reader(file).trial(*current().best_trial_id)->params;
    record.status = db::TrialStatus::kFailed;
    record.failure_reason = "added by the test";
    writer.record_trial(current().id, record);
  };
  const auto trials_in = [](const std::shared_ptr<const RunReport>& report) {
    return report->data()["runs"][0]["summary"]["trials"].get<int>();
  };
  ReportCache slow("", 8, 1e9);  // a run that is never computed again while it runs
  ReportCache eager("", 8, 0);
  const reports::ReportOptions options;
  const auto get = [&](ReportCache& cache) {
    return cache.get(db::Reader(file), current(), options, DatabaseStamp::of(file));
  };
  const std::shared_ptr<const RunReport> first = get(slow);
  EXPECT_EQ(get(eager)->text(), first->text());
  add_trial();
  EXPECT_EQ(get(slow), first);  // the kept data
  EXPECT_EQ(trials_in(get(eager)), trials_in(first) + 1);
  {
    db::Writer writer(file, db::Durability::kProcessCrashSafe);
    writer.set_run_status(current().id, db::RunStatus::kFinished);
  }
  EXPECT_EQ(trials_in(get(slow)), trials_in(first) + 1);  // not running: current at once
  fs::remove_all(directory);
}

TEST(ServeAddress, LoopbackOnly) {
  for (const char* host : {"127.0.0.1", "127.1.2.3", "::1", "localhost"}) EXPECT_TRUE(is_loopback(host)) << host;
  for (const char* host : {"0.0.0.0", "192.168.1.4", "::", "128.0.0.1", "example.org"}) EXPECT_FALSE(is_loopback(host)) << host;
}

}  // namespace
}  // namespace teamtune::serve
