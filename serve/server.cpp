// The routes of teamtune serve (docs/SERVE.md has the table). Each request takes a
// read-only db::Reader of its own from the pool (serve/reader_pool.h): a Reader serves one
// thread at a time, each of its reads sees the newest commit, and a database replaced by
// another file is noticed at the next request.
#include "serve/server.h"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <semaphore>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "base/files.h"
#include "base/text.h"
#include "db/reader.h"
#include "reports/assets.h"
#include "reports/html.h"
#include "serve/assets.h"
#include "serve/encoding.h"
#include "serve/live.h"
#include "serve/reader_pool.h"
#include "serve/report_cache.h"
#include "serve/stored_state.h"
#include "process/git_commit.h"
#include "execution/match_executor.h"
#include "tuner/run_config.h"
#include "tuner/stored_run.h"
#include "tuner/validation.h"

// last: it brings <httplib.h> and so <resolv.h>, whose _res macro would rename a
// parameter of Eigen's
#include "serve/deadline_server.h"

namespace teamtune::serve {
namespace {

using json = nlohmann::ordered_json;

// An answer other than 200 with its one-line reason.
struct HttpError : std::runtime_error {
  HttpError(int http_status, const std::string& message) : std::runtime_error(message), status(http_status) {}
  int status;
};

constexpr const char* kPageType = "text/html; charset=utf-8";
// The pages allow requests to their own server alone (a run page polls it); nothing else.
constexpr const char* kPagePolicy =
    "default-src 'none'; connect-src 'self'; script-src 'unsafe-inline' 'unsafe-eval'; "
    "style-src 'unsafe-inline'; img-src data: blob:";

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The id of a route's (\d{1,18}) group: at most 18 digits, so it always fits.
std::int64_t id_of(const httplib::Request& request) { return std::stoll(request.matches[1].str()); }

// One request's view of the database: its reader, and what is kept of the database as of
// the stamp taken when the request began (serve/stored_state.h).
struct View {
  const db::Reader& reader;
  StoredState& state;
  DatabaseStamp stamp;
  std::vector<db::RunSummary> runs() const { return state.runs(reader, stamp); }
  db::RunActivity activity(std::int64_t run_id) const { return state.activity(reader, run_id, stamp); }
  std::shared_ptr<const tuner::RunConfig> config(std::int64_t run_id) const { return state.config(reader, run_id, stamp); }
};

db::RunSummary run_with_id(const View& view, std::int64_t id) {
  for (const db::RunSummary& run : view.runs()) {
    if (run.id == id) return run;
  }
  throw HttpError(404, "no run with id " + std::to_string(id));
}

// The runs of /compare?runs=ID,ID,...: 2 to kMostCompared known ids, each once.
constexpr std::size_t kMostCompared = 12;
std::vector<std::string> compared_run_names(const View& view, const httplib::Request& request) {
  const std::string list = request.get_param_value("runs");
  std::vector<std::int64_t> ids;
  for (std::size_t from = 0; from <= list.size();) {
    const std::size_t comma = std::min(list.find(',', from), list.size());
    const std::string id = list.substr(from, comma - from);
    if (id.empty() || id.size() > 18 || id.find_first_not_of("0123456789") != std::string::npos) {
      throw HttpError(400, "runs=" + base::shortened(list, 100) + ": a comma-separated list of run ids");
    }
    if (std::find(ids.begin(), ids.end(), std::stoll(id)) != ids.end()) throw HttpError(400, "runs: run " + id + " twice");
    ids.push_back(std::stoll(id));
    from = comma + 1;
  }
  if (ids.size() < 2 || ids.size() > kMostCompared) {
    throw HttpError(400, "runs: 2 to " + std::to_string(kMostCompared) + " runs to compare, not " +
                             std::to_string(ids.size()));
  }
  std::vector<std::string> names;
  for (const std::int64_t id : ids) names.push_back(run_with_id(view, id).name);
  return names;
}

json run_json(const View& view, const db::RunSummary& run, double now) {
  const db::RunActivity activity = view.activity(run.id);
  const std::shared_ptr<const tuner::RunConfig> config = view.config(run.id);
  return run_row(run, activity, live_figures(run, activity, config.get(), now));
}

json runs_json(const View& view) {
  const double now = now_seconds();
  json rows = json::array();
  for (const db::RunSummary& run : view.runs()) rows.push_back(run_json(view, run, now));
  return {{"database", view.reader.file().string()}, {"now", now}, {"runs", std::move(rows)}};
}

db::TrialDetail trial_with_id(const db::Reader& reader, std::int64_t id) {
  std::optional<db::TrialDetail> trial = reader.trial(id);
  if (!trial) throw HttpError(404, "no trial with id " + std::to_string(id));
  return *std::move(trial);
}

json trial_json(const db::Reader& reader, const db::TrialDetail& trial) {
  const db::TrialSummary& s = trial.summary;
  json params = json::array();
  for (const db::TrialParam& p : trial.params) params.push_back({{"situation", p.situation}, {"goal", p.goal}, {"value", p.value}});
  json matches = json::array();
  int position = 0;
  for (const db::MatchRow& m : trial.matches) {
    matches.push_back({{"position", ++position},
                       {"seed", m.seed},
                       {"opponent", m.opponent},
                       {"side", db::to_string(m.side)},
                       {"goals_for", m.goals_for},
                       {"goals_against", m.goals_against},
                       {"state_hash", base::hash_hex(m.state_hash)},
                       {"wall_seconds", m.wall_seconds},
                       // read as strictly as any stored JSON: damaged, it is a 503 naming the row
                       {"stats", base::parse_ordered_json_text(
                                     m.stats_json, reader.file().string() + ": trial " + std::to_string(s.id) +
                                                       " match " + std::to_string(position) + " stats_json")}});
  }
  return {{"id", s.id},
          {"run_id", s.run_id},
          {"run_name", trial.run_name},
          {"number", s.number},
          {"status", db::to_string(s.status)},
          {"failure_reason", s.failure_reason.empty() ? json(nullptr) : json(s.failure_reason)},
          {"objective", s.objective ? json(*s.objective) : json(nullptr)},
          {"standard_error", s.standard_error ? json(*s.standard_error) : json(nullptr)},
          {"match_count", s.match_count},
          {"wall_seconds", s.wall_seconds},
          {"finished_at", s.finished_at},
          {"training_blocks", s.training_blocks},
          {"final_blocks", s.final_blocks},
          {"params", std::move(params)},
          {"matches", std::move(matches)}};
}

// A stored match of a trial: /trials/ID/matches/POSITION, the position from 1.
ReplayKey replay_key(const httplib::Request& request) {
  return {std::stoll(request.matches[1].str()), std::stoi(request.matches[2].str())};
}

std::string match_path(const ReplayKey& key) {
  return "/trials/" + std::to_string(key.trial) + "/matches/" + std::to_string(key.match);
}

const db::MatchRow& stored_match(const db::TrialDetail& trial, int position) {
  if (position < 1 || static_cast<std::size_t>(position) > trial.matches.size()) {
    throw HttpError(404, "trial " + std::to_string(trial.summary.id) + " has " + std::to_string(trial.matches.size()) +
                             " stored matches, no match " + std::to_string(position));
  }
  return trial.matches[static_cast<std::size_t>(position) - 1];
}

// What the replay of a stored match plays: the trial's weights against the stored
// opponent, on the stored seed and side, with the run's match config.
ReplayJob replay_job(const db::Reader& reader, const ReplayKey& key) {
  const db::TrialDetail trial = trial_with_id(reader, key.trial);
  const db::MatchRow& stored = stored_match(trial, key.match);
  const tuner::RunConfig config = tuner::stored_run_config(reader, trial.summary.run_id);
  tuner::ReplayPlan plan = tuner::replay_plan(trial, config);
  const std::size_t index = static_cast<std::size_t>(key.match) - 1;
  ReplayJob job;
  job.config = config.match_config;
  job.slot = plan.slots[index];
  job.task = std::move(plan.tasks[index]);
  job.task.record = true;
  job.stored = stored;
  job.timeout_seconds = execution::default_match_timeout_seconds(config.match_config);
  job.title = "trial " + std::to_string(trial.summary.number) + " of run " + trial.run_name + " · match " +
              std::to_string(key.match);
  return job;
}

json replay_json(const ReplayKey& key, const ReplayState& state) {
  json body = {{"trial", key.trial}, {"match", key.match}, {"state", to_string(state.phase)}};
  switch (state.phase) {
    case ReplayState::Phase::kQueued: body["ahead"] = state.ahead; break;
    case ReplayState::Phase::kRunning:
      body["seconds"] = state.seconds;
      body["stored_wall_seconds"] = state.stored.wall_seconds;
      break;
    case ReplayState::Phase::kDone:
      body["seconds"] = state.seconds;
      body["identical"] = !state.difference;
      body["difference"] = state.difference ? json(*state.difference) : json(nullptr);
      body["replayed"] = {{"goals_for", state.replayed->goals_for},
                          {"goals_against", state.replayed->goals_against},
                          {"state_hash", base::hash_hex(state.replayed->state_hash)}};
      body["page"] = match_path(key) + "/replay";
      break;
    case ReplayState::Phase::kFailed: body["error"] = state.error; break;
  }
  return body;
}

std::string page_head(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         reports::escape_html(title) + "</title>\n<style>\n" + std::string(reports::assets::report_css()) +
         std::string(assets::serve_css()) + "</style>\n</head>\n<body>\n";
}

std::string runs_page(const std::string& database) {
  std::string html = page_head("teamtune serve · " + database);
  html += "<header class=\"page\">\n<h1>teamtune serve</h1>\n<p class=\"meta\">database <code id=\"database\">" +
          reports::escape_html(database) + "</code> · read-only · refreshed every 2 s</p>\n</header>\n<main>\n";
  html += "<section class=\"run\">\n<h2>Runs</h2>\n<p class=\"warning\" id=\"problem\" hidden></p>\n";
  html += "<p class=\"note\">Tick two runs or more to see them side by side.</p>\n<p><a id=\"compare\" hidden></a></p>\n";
  html += "<table class=\"runs\">\n<thead><tr><th></th><th class=\"num\">id</th><th>name</th><th>algorithm</th><th>state</th>"
          "<th class=\"num\">trials</th><th class=\"num\">failed</th><th class=\"num\">best ± SE</th>"
          "<th class=\"num\">matches/s</th><th class=\"num\">ends in</th><th class=\"num\">latest trial</th></tr></thead>\n"
          "<tbody id=\"runs-body\"></tbody>\n</table>\n";
  html += "<p class=\"empty\" id=\"runs-empty\" hidden>The database has no tuning run yet.</p>\n";
  html += "<noscript><p class=\"empty\">This page needs JavaScript; <code>/api/runs</code> has the same as JSON.</p>"
          "</noscript>\n</section>\n</main>\n";
  html += "<script>" + reports::inline_script(assets::format_js()) + "</script>\n";
  html += "<script>" + reports::inline_script(assets::runs_js()) + "</script>\n</body>\n</html>\n";
  return html;
}

std::string status_line(const json& row) {
  return "<p class=\"live live-" + reports::escape_html(row["state"].get<std::string>()) +
         "\" id=\"live\" data-run=\"" + std::to_string(row["id"].get<std::int64_t>()) + "\" data-trials=\"" +
         std::to_string(row["trials"].get<int>()) + "\" data-status=\"" +
         reports::escape_html(row["status"].get<std::string>()) + "\">" +
         reports::escape_html(row["state"].get<std::string>()) + " · " + std::to_string(row["trials"].get<int>()) +
         " trials</p>\n<p><a href=\"/\">all runs</a></p>\n";
}

std::string trial_page(const db::TrialDetail& trial) {
  const db::TrialSummary& s = trial.summary;
  const std::string title = "trial " + std::to_string(s.number) + " of run " + trial.run_name;
  std::string html = page_head("teamtune serve · " + title);
  html += "<header class=\"page\">\n<h1>" + reports::escape_html(title) + "</h1>\n<p class=\"meta\">id " +
          std::to_string(s.id) + " · " + std::string(db::to_string(s.status)) + " · objective " +
          (s.objective ? base::fixed_text(*s.objective, 4) : std::string("–")) +
          (s.standard_error ? " ± " + base::fixed_text(*s.standard_error, 4) : std::string()) + " · " +
          std::to_string(s.match_count) + " matches</p>\n</header>\n<main>\n<section class=\"run\">\n";
  html += "<p><a href=\"/runs/" + std::to_string(s.run_id) + "\">the run</a> · <a href=\"/trials/" +
          std::to_string(s.id) + "/weights.json\" download>weights file</a></p>\n";
  if (!s.failure_reason.empty()) html += "<p class=\"warning\">" + reports::escape_html(s.failure_reason) + "</p>\n";
  html += "<h3>Matches</h3>\n<table class=\"runs\"><thead><tr><th class=\"num\">#</th><th class=\"num\">seed</th>"
          "<th>opponent</th><th>side</th><th class=\"num\">score</th><th>state hash</th>"
          "<th class=\"num\">wall s</th><th></th></tr></thead><tbody>\n";
  int position = 0;
  for (const db::MatchRow& m : trial.matches) {
    ++position;  // apart: the operands of + below are evaluated in no fixed order
    html += "<tr><td class=\"num\">" + std::to_string(position) + "</td><td class=\"num\">" +
            std::to_string(m.seed) + "</td><td>" + reports::escape_html(m.opponent) + "</td><td>" +
            std::string(db::to_string(m.side)) + "</td><td class=\"num\">" + std::to_string(m.goals_for) + ":" +
            std::to_string(m.goals_against) + "</td><td><code>" + base::hash_hex(m.state_hash) +
            "</code></td><td class=\"num\">" + base::fixed_text(m.wall_seconds, 2) + "</td><td><a class=\"watch\" href=\"" +
            match_path({s.id, position}) + "\">watch</a></td></tr>\n";
  }
  html += "</tbody></table>\n<h3>Weights</h3>\n<table class=\"runs\"><thead><tr><th>situation</th><th>goal</th>"
          "<th class=\"num\">weight</th></tr></thead><tbody>\n";
  for (const db::TrialParam& p : trial.params) {
    html += "<tr><td>" + reports::escape_html(p.situation) + "</td><td>" + reports::escape_html(p.goal) +
            "</td><td class=\"num\">" + base::exact_text(p.value) + "</td></tr>\n";
  }
  html += "</tbody></table>\n</section>\n</main>\n</body>\n</html>\n";
  return html;
}

std::string watch_page(const db::TrialDetail& trial, const ReplayKey& key, const db::RunSummary& run,
                       const ReplayOptions& replays) {
  const db::MatchRow& m = stored_match(trial, key.match);
  const std::string title = "match " + std::to_string(key.match) + " of trial " + std::to_string(trial.summary.number) +
                            " of run " + trial.run_name;
  std::string html = page_head("teamtune serve · " + title);
  html += "<header class=\"page\">\n<h1>" + reports::escape_html(title) + "</h1>\n<p class=\"meta\">seed " +
          std::to_string(m.seed) + " · against " + reports::escape_html(m.opponent) + " · tuned team " +
          std::string(db::to_string(m.side)) + " · stored score " + std::to_string(m.goals_for) + ":" +
          std::to_string(m.goals_against) + " · state hash <code>" + base::hash_hex(m.state_hash) +
          "</code></p>\n</header>\n<main>\n<section class=\"run\">\n";
  html += "<p><a href=\"/trials/" + std::to_string(key.trial) + "\">the trial</a></p>\n";
  html += "<p class=\"live\" id=\"replay-state\" data-api=\"/api" + match_path(key) + "/replay\">asking the server "
          "to play the match again</p>\n";
  const std::string built = process::git_commit();
  if (run.git_commit != built) {
    html += "<p class=\"warning\">The run was stored by build <code>" +
            reports::escape_html(run.git_commit.empty() ? "unknown" : run.git_commit) +
            "</code>, this server is build <code>" + reports::escape_html(built.empty() ? "unknown" : built) +
            "</code>: another build may play the match differently.</p>\n";
  }
  html += "<p class=\"note\">The database holds a match's seed, teams and state hash, not its frames: the server plays "
          "it again in a worker process, with the run's match config, and compares score and state hash with the "
          "stored ones. It plays " + std::to_string(replays.at_once) + " at a time; up to " +
          std::to_string(replays.waiting) + " more wait their turn.</p>\n";
  html += "<noscript><p class=\"empty\">This page needs JavaScript; <code>/api" + match_path(key) +
          "/replay</code> has the replay's state as JSON.</p></noscript>\n</section>\n</main>\n";
  html += "<script>" + reports::inline_script(assets::format_js()) + "</script>\n";
  html += "<script>" + reports::inline_script(assets::watch_js()) + "</script>\n</body>\n</html>\n";
  return html;
}

// Bodies from this size on go out gzipped to clients that take it; below, the header and
// the work cost more than the bytes saved.
constexpr std::size_t kGzipFrom = 1024;

bool takes_gzip(const httplib::Request& request) { return accepts_gzip(request.get_header_value("Accept-Encoding")); }

// A Range header against a body of `size` bytes: one range, within the body, or 416.
// httplib (0.11) honours any number of ranges, overlapping ones too (800 ranges of
// 0-999999 made 800 MB of a 7 KB request), and passes a range past the end on to the body
// unchecked; so one range is kept, clamped to the body as RFC 9110 says, and anything else
// refused. httplib applies request.ranges after the handler and gives the handler no other
// way to change them; the Request is its own non-const object (Server::process_request),
// so changing it here is defined.
bool range_refused(const httplib::Request& request, httplib::Response& response, std::size_t size) {
  auto& ranges = const_cast<httplib::Ranges&>(request.ranges);
  if (ranges.empty()) return false;
  const auto length = static_cast<ssize_t>(size);
  std::string why;
  if (ranges.size() > 1) {
    why = "one range at a time";
  } else if (auto& [first, last] = ranges.front(); first == -1 && last == -1) {
    // "bytes=-": the whole body
    ranges.clear();
    return false;
  } else if (first == -1) {  // the last `last` bytes
    if (last > 0 && length > 0) {
      first = std::max<ssize_t>(0, length - last);
      last = length - 1;
      return false;
    }
    why = "the range holds no byte of the body";
  } else if (first < length) {
    last = last == -1 ? length - 1 : std::min<ssize_t>(last, length - 1);
    return false;
  } else {
    why = "the range starts past the end of the body";
  }
  ranges.clear();
  response.status = 416;
  response.set_header("Content-Range", "bytes */" + std::to_string(size));
  response.set_header("Cache-Control", "no-store");
  response.set_content("range not satisfiable: " + why + " (" + std::to_string(size) + " bytes)\n",
                       "text/plain; charset=utf-8");
  return true;
}

// `bytes` as the body, as they are: a content provider of known length is the one body
// httplib does not compress again (serve/encoding.h). `owner` keeps them alive until sent.
void send_bytes(const httplib::Request& request, httplib::Response& response, const std::string& content_type,
                std::string_view bytes, std::shared_ptr<const void> owner, bool gzipped) {
  if (range_refused(request, response, bytes.size())) return;
  response.set_header("Vary", "Accept-Encoding");
  if (gzipped) response.set_header("Content-Encoding", "gzip");
  if (bytes.empty()) {
    response.set_content("", content_type);
    return;
  }
  response.set_content_provider(bytes.size(), content_type,
                                [bytes, owner = std::move(owner)](std::size_t offset, std::size_t length,
                                                                  httplib::DataSink& sink) {
                                  // never past the body, whatever a range asked
                                  if (offset >= bytes.size()) return false;
                                  return sink.write(bytes.data() + offset, std::min(length, bytes.size() - offset));
                                });
}

// a body made for this request: gzipped here when the client takes it and it is large enough
void send_text(const httplib::Request& request, httplib::Response& response, const std::string& content_type,
               std::string text) {
  const bool gzipped = text.size() >= kGzipFrom && takes_gzip(request);
  auto bytes = std::make_shared<const std::string>(gzipped ? gzip(text) : std::move(text));
  send_bytes(request, response, content_type, *bytes, bytes, gzipped);
}

void send_json(const httplib::Request& request, httplib::Response& response, const json& body) {
  response.set_header("Cache-Control", "no-store");
  send_text(request, response, "application/json", body.dump(-1, ' ', false, json::error_handler_t::replace));
}

void page_headers(httplib::Response& response) {
  response.set_header("Cache-Control", "no-store");
  response.set_header("Content-Security-Policy", kPagePolicy);
}

void send_page(const httplib::Request& request, httplib::Response& response, std::string html) {
  page_headers(response);
  send_text(request, response, kPageType, std::move(html));
}

// what httplib's own refusals say
std::string status_reason(int status) {
  switch (status) {
    case 400: return "bad request";
    case 405: return "method not allowed: the server only reads";
    case 413: return "request too large";
    case 414: return "request URI too long";
    default: return "HTTP status " + std::to_string(status);
  }
}

bool is_api(const httplib::Request& request) { return request.path.rfind("/api/", 0) == 0; }

void send_error(const httplib::Request& request, httplib::Response& response, int status, const std::string& message) {
  // an error goes out whole, whatever range was asked (see range_refused)
  const_cast<httplib::Ranges&>(request.ranges).clear();
  response.status = status;
  const std::string shown = base::shortened(message, 300);
  // set_content, not send_text: the error handler below tells errors already answered by
  // their body, and these few bytes are not worth compressing anyway
  if (is_api(request)) {
    response.set_header("Cache-Control", "no-store");
    response.set_content(json{{"error", shown}}.dump(-1, ' ', false, json::error_handler_t::replace),
                         "application/json");
  } else {
    response.set_header("Cache-Control", "no-store");
    response.set_content(shown + "\n", "text/plain; charset=utf-8");
  }
}

}  // namespace

// Connections read at once beyond --threads: each holds a thread only until its request
// has arrived or its deadline passed (ServeOptions::request_seconds), so as many slow
// clients as this cannot keep others waiting longer than that deadline.
constexpr int kReadingConnections = 64;

bool is_loopback(const std::string& host) {
  if (host == "localhost" || host == "::1") return true;
  in_addr address{};
  return inet_pton(AF_INET, host.c_str(), &address) == 1 && (ntohl(address.s_addr) >> 24) == 127;
}

struct Server::Impl {
  explicit Impl(ServeOptions given)
      : options(std::move(given)),
        readers(options.db),
        stored(options.db),
        reports_cache(std::string(assets::format_js()) + std::string(assets::live_js())),
        working(std::clamp(options.threads, 1, kMaxThreads)),
        http(std::chrono::milliseconds(static_cast<long long>(1000 * options.request_seconds))) {}

  std::shared_ptr<const db::Reader> reader() { return readers.take(); }
  View view(const db::Reader& db) { return {db, stored, stored.stamp()}; }

  using Request = httplib::Request;
  using Response = httplib::Response;

  // The handlers of GET, one per route; each may throw HttpError, std::invalid_argument
  // (the database cannot be read as teamtune's: 503) or anything else (500), see
  // answer_exception.
  void serve_runs_page(const Request& request, Response& response) {
    send_page(request, response, runs_page(options.db.string()));
  }

  void serve_runs(const Request& request, Response& response) {
    const auto lease = reader();
    send_json(request, response, runs_json(view(*lease)));
  }

  void serve_run_activity(const Request& request, Response& response) {
    const auto lease = reader();
    const View now = view(*lease);
    send_json(request, response, run_json(now, run_with_id(now, id_of(request)), now_seconds()));
  }

  void serve_run_report(const Request& request, Response& response) {
    const auto lease = reader();
    const db::Reader& db = *lease;
    const View now = view(db);
    const std::shared_ptr<const RunReport> report =
        reports_cache.get(db, run_with_id(now, id_of(request)), options.report, now.stamp);
    response.set_header("Cache-Control", "no-store");
    const bool gzipped = takes_gzip(request);
    send_bytes(request, response, "application/json", gzipped ? report->text_gzip() : report->text(), report, gzipped);
  }

  void serve_run_page(const Request& request, Response& response) {
    const auto lease = reader();
    const db::Reader& db = *lease;
    const View now = view(db);
    const db::RunSummary run = run_with_id(now, id_of(request));
    // the status line first, so the page never shows more trials than its data holds
    const json row = run_json(now, run, now_seconds());
    const std::shared_ptr<const RunReport> report = reports_cache.get(db, run, options.report, now.stamp);
    page_headers(response);
    if (takes_gzip(request)) {
      auto page = std::make_shared<const std::string>(report->page_gzip(status_line(row)));
      send_bytes(request, response, kPageType, *page, page, true);
    } else {
      send_text(request, response, kPageType, report->page(status_line(row)));
    }
  }

  // several runs side by side: the report's own comparison (best-so-far curves overlaid,
  // best values side by side) above each run's section
  void serve_compare(const Request& request, Response& response) {
    const auto lease = reader();
    const db::Reader& db = *lease;
    reports::ReportOptions report = options.report;
    report.runs = compared_run_names(view(db), request);
    const reports::ServedPage served{"", "<p><a href=\"/\">all runs</a></p>\n"};
    send_page(request, response, reports::render_report(reports::report_data(db, report), &served));
  }

  void serve_trial(const Request& request, Response& response) {
    const auto lease = reader();
    const db::Reader& db = *lease;
    send_json(request, response, trial_json(db, trial_with_id(db, id_of(request))));
  }

  void serve_trial_page(const Request& request, Response& response) {
    send_page(request, response, trial_page(trial_with_id(*reader(), id_of(request))));
  }

  void serve_trial_weights(const Request& request, Response& response) {
    const auto lease = reader();
    const db::Reader& db = *lease;
    const db::TrialDetail trial = trial_with_id(db, id_of(request));
    const tuner::RunConfig config = tuner::stored_run_config(db, trial.summary.run_id);
    const evaluator::Weights weights =
        tuner::weights_of(trial.params, config, db.file().string() + ": trial " + std::to_string(trial.summary.id));
    response.set_header("Content-Disposition",
                        "attachment; filename=\"trial-" + std::to_string(trial.summary.id) + ".json\"");
    response.set_header("Cache-Control", "no-store");
    send_text(request, response, "application/json", weights.to_json().dump(2) + "\n");
  }

  // a stored match played again: its page follows the replay, the API queues it
  void serve_watch_page(const Request& request, Response& response) {
    const auto lease = reader();
    const db::Reader& db = *lease;
    const ReplayKey key = replay_key(request);
    const db::TrialDetail trial = trial_with_id(db, key.trial);
    send_page(request, response, watch_page(trial, key, run_with_id(view(db), trial.summary.run_id), replays->options()));
  }

  void serve_replay_state(const Request& request, Response& response) {
    const ReplayKey key = replay_key(request);
    send_json(request, response, replay_json(key, replays->state(key, [&] { return replay_job(*reader(), key); })));
  }

  void serve_replay_page(const Request& request, Response& response) {
    const ReplayKey key = replay_key(request);
    const std::shared_ptr<const std::string> page = replays->page(key);
    if (!page) {
      // not played (or no longer kept): its page plays it and comes back here
      response.set_redirect(match_path(key), 303);
      return;
    }
    page_headers(response);
    if (takes_gzip(request)) {
      send_text(request, response, kPageType, *page);
    } else {
      send_bytes(request, response, kPageType, *page, page, false);
    }
  }

  static void answer_exception(const Request& request, Response& response, std::exception_ptr error) {
    try {
      std::rethrow_exception(error);
    } catch (const HttpError& e) {
      send_error(request, response, e.status, e.what());
    } catch (const ReplaysBusy& e) {
      send_error(request, response, 503, e.what());
    } catch (const std::invalid_argument& e) {
      send_error(request, response, 503, std::string("the database cannot be read: ") + e.what());
    } catch (const std::exception& e) {
      send_error(request, response, 500, std::string("internal error: ") + e.what());
    } catch (...) {
      send_error(request, response, 500, "internal error");
    }
  }

  // statuses httplib sets itself (no route, URI too long, bad request): a short reason
  static httplib::Server::HandlerResponse answer_status(const Request& request, Response& response) {
    if (!response.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
    send_error(request, response, response.status,
               response.status == 404 ? "no such page: " + base::shortened(request.path, 100)
                                      : status_reason(response.status));
    return httplib::Server::HandlerResponse::Handled;
  }

  struct Route {
    const char* path;  // a regular expression over the whole path; (\d{1,18}) and (\d{1,6}) capture ids
    void (Impl::*handle)(const Request&, Response&);
  };

  void add_routes() {
    // docs/SERVE.md has the table with what each answers
    static constexpr Route kRoutes[] = {
        {"/", &Impl::serve_runs_page},
        {"/api/runs", &Impl::serve_runs},
        {R"(/api/runs/(\d{1,18})/activity)", &Impl::serve_run_activity},
        {R"(/api/runs/(\d{1,18}))", &Impl::serve_run_report},
        {R"(/runs/(\d{1,18}))", &Impl::serve_run_page},
        {"/compare", &Impl::serve_compare},
        {R"(/api/trials/(\d{1,18}))", &Impl::serve_trial},
        {R"(/trials/(\d{1,18}))", &Impl::serve_trial_page},
        {R"(/trials/(\d{1,18})/weights\.json)", &Impl::serve_trial_weights},
        {R"(/trials/(\d{1,18})/matches/(\d{1,6}))", &Impl::serve_watch_page},
        {R"(/api/trials/(\d{1,18})/matches/(\d{1,6})/replay)", &Impl::serve_replay_state},
        {R"(/trials/(\d{1,18})/matches/(\d{1,6})/replay)", &Impl::serve_replay_page},
    };
    // Each handler holds one of the --threads work slots while it runs: the connection
    // threads are more (kReadingConnections beyond them), so that clients slow to send
    // their request wait for their own deadline, not for a thread, while at most --threads
    // requests are worked on at once.
    for (const Route& route : kRoutes) {
      http.Get(route.path, [this, handle = route.handle](const Request& request, Response& response) {
        working.acquire();
        struct Release {
          std::counting_semaphore<kMaxThreads>& slots;
          ~Release() { slots.release(); }
        } release{working};
        (this->*handle)(request, response);
      });
    }
    http.set_exception_handler(answer_exception);
    http.set_error_handler(httplib::Server::HandlerWithResponse(answer_status));
    // nothing writes: every other method is refused on every path
    const auto refuse = [](const Request& request, Response& response) {
      send_error(request, response, 405, status_reason(405));
    };
    http.Post(".*", refuse);
    http.Put(".*", refuse);
    http.Patch(".*", refuse);
    http.Delete(".*", refuse);
    http.set_default_headers({{"X-Content-Type-Options", "nosniff"}, {"Referrer-Policy", "no-referrer"}});
  }

  ServeOptions options;
  ReaderPool readers;
  StoredState stored;
  ReportCache reports_cache;
  std::unique_ptr<ReplayQueue> replays;
  std::counting_semaphore<kMaxThreads> working;  // the --threads work slots
  DeadlineServer http;
};

Server::Server(ServeOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  impl_->reader();  // the file must open as a trial database before anything is served
  if (impl_->options.threads < 1) {
    throw std::invalid_argument("--threads " + std::to_string(impl_->options.threads) + ": must be >= 1");
  }
  impl_->replays = std::make_unique<ReplayQueue>(impl_->options.replays);
  if (impl_->options.threads > kMaxThreads) {
    throw std::invalid_argument("--threads " + std::to_string(impl_->options.threads) + ": must be at most " +
                                std::to_string(kMaxThreads));
  }
  if (!(impl_->options.request_seconds > 0)) throw std::invalid_argument("the request time must be positive");
  const int threads = impl_->options.threads + kReadingConnections;
  impl_->http.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  // one request per connection: a browser polling every 2 s must not hold a thread between polls
  impl_->http.set_keep_alive_max_count(1);
  impl_->http.set_payload_max_length(64 * 1024);
  // SO_REUSEADDR alone: httplib's default adds SO_REUSEPORT, with which a second server on
  // the same port would share it silently instead of being refused
  impl_->http.set_socket_options([](socket_t socket) {
    const int yes = 1;
    ::setsockopt(socket, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  impl_->http.set_read_timeout(5);
  impl_->http.set_write_timeout(5);
  impl_->add_routes();
}

Server::~Server() = default;

int Server::bind() {
  const ServeOptions& o = impl_->options;
  const std::string address = o.host + ":" + std::to_string(o.port);
  if (o.port < 0 || o.port > 65535) throw std::invalid_argument("--port " + std::to_string(o.port) + ": must be 0..65535");
  const int port = o.port == 0 ? impl_->http.bind_to_any_port(o.host) : (impl_->http.bind_to_port(o.host, o.port) ? o.port : -1);
  if (port < 0) {
    throw std::invalid_argument("--host " + o.host + " --port " + std::to_string(o.port) + ": cannot listen on " +
                                address + " (an address of this machine? a port in use?)");
  }
  return port;
}

void Server::run() { impl_->http.listen_after_bind(); }

void Server::stop() { impl_->http.stop(); }

}  // namespace teamtune::serve
