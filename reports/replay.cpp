#include "reports/replay.h"

#include <fstream>
#include <limits>
#include <stdexcept>

#include "base/files.h"
#include "reports/assets.h"
#include "reports/html.h"

namespace teamtune::reports {
namespace {

using json = nlohmann::json;

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& problem) {
  throw std::invalid_argument(source + ": " + key + ": " + problem);
}

const json& member(const json& record, const std::string& source, const char* key) {
  const auto found = record.find(key);
  if (found == record.end()) fail(source, key, "missing (not a teamtune match record?)");
  return *found;
}

// The codes of one frame (whose shape is checked) name what the record lists: a play
// mode of `modes`, a side, scores >= 0, and per player a situation of `situations` and
// a team action of `team_actions`, or -1 for none.
void check_frame_codes(const json& frame, const json& record, const std::string& source, const std::string& key) {
  const auto code = [&](std::size_t column) { return frame[column].get<long long>(); };
  const auto within = [&](std::size_t column, long long lo, long long hi, const std::string& what) {
    if (code(column) < lo || code(column) > hi) {
      fail(source, key + "[" + std::to_string(column) + "] = " + std::to_string(code(column)),
           "must be " + what + " (" + std::to_string(lo) + ".." + std::to_string(hi) + ")");
    }
  };
  const auto last_of = [](const json& names) { return static_cast<long long>(names.size()) - 1; };
  within(2, 0, last_of(record["modes"]), "a play mode of 'modes'");
  within(3, 0, 1, "a side, 0 left or 1 right");
  within(4, 0, std::numeric_limits<int>::max(), "a score");
  within(5, 0, std::numeric_limits<int>::max(), "a score");
  const std::size_t players = 2 * record["players_per_team"].get<std::size_t>();
  const std::size_t decisions = 9 + 2 * players;
  for (std::size_t p = 0; p < players; ++p) {
    within(decisions + 2 * p, -1, last_of(record["situations"]), "a situation of 'situations', or -1");
    const std::size_t column = decisions + 2 * p + 1;
    if (code(column) != -1 && !record["team_actions"].contains(std::to_string(code(column)))) {
      fail(source, key + "[" + std::to_string(column) + "] = " + std::to_string(code(column)),
           "must be a team action of 'team_actions', or -1");
    }
  }
}

}  // namespace

void check_match_record(const json& record, const std::string& source) {
  if (!record.is_object()) fail(source, "the document", "must be a JSON object (a teamtune match record)");
  const json& format = member(record, source, "format");
  if (format != "teamtune-match-record") {
    fail(source, "format = " + format.dump(), "must be \"teamtune-match-record\"");
  }
  const json& version = member(record, source, "version");
  if (!version.is_number_integer() || version.get<long long>() < 1) fail(source, "version = " + version.dump(), "must be a positive integer");
  if (version.get<long long>() > kReplayRecordVersion) {
    fail(source, "version = " + version.dump(),
         "this teamtune plays match records up to version " + std::to_string(kReplayRecordVersion) + "; use a newer teamtune");
  }
  const json& players = member(record, source, "players_per_team");
  if (!players.is_number_integer() || players.get<long long>() < 1 || players.get<long long>() > 11) {
    fail(source, "players_per_team = " + players.dump(), "must be 1..11");
  }
  const json& field = member(record, source, "field");
  for (const char* key : {"length", "width", "goal_width"}) {
    if (!field.is_object() || !field.contains(key) || !field[key].is_number() || field[key].get<double>() <= 0) {
      fail(source, std::string("field.") + key, "must be a positive number");
    }
  }
  const json& teams = member(record, source, "teams");
  if (!teams.is_object() || !teams.contains("left") || !teams.contains("right") || !teams["left"].is_string() ||
      !teams["right"].is_string()) {
    fail(source, "teams", "must be {\"left\": name, \"right\": name}");
  }
  for (const char* key : {"modes", "situations"}) {
    const json& names = member(record, source, key);
    if (!names.is_array()) fail(source, key, "must be an array of names");
    for (const json& name : names) {
      if (!name.is_string()) fail(source, key, "must be an array of names");
    }
  }
  const json& actions = member(record, source, "team_actions");
  if (!actions.is_object()) fail(source, "team_actions", "must be an object code -> name");
  const json& frames = member(record, source, "frames");
  if (!frames.is_array() || frames.empty()) fail(source, "frames", "must be a non-empty array");
  const std::size_t width = 9 + 4 * 2 * players.get<std::size_t>();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const json& frame = frames[i];
    if (!frame.is_array() || frame.size() != width) {
      fail(source, "frames[" + std::to_string(i) + "]",
           "must be an array of " + std::to_string(width) + " integers (players_per_team = " + players.dump() + ")");
    }
    for (const json& value : frame) {
      if (!value.is_number_integer()) fail(source, "frames[" + std::to_string(i) + "]", "must hold integers only");
    }
    check_frame_codes(frame, record, source, "frames[" + std::to_string(i) + "]");
  }
}

std::string render_replay(const json& record, const std::string& source, const std::string& banner_html,
                          bool banner_warns) {
  check_match_record(record, source);
  const std::string title = record["teams"]["left"].get<std::string>() + " – " +
                            record["teams"]["right"].get<std::string>() + " · seed " +
                            (record.contains("seed") ? record["seed"].dump() : std::string("?"));
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
          "style-src 'unsafe-inline'; img-src data: blob:\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>teamtune replay · " + escape_html(title) + "</title>\n";
  html += "<style>\n" + std::string(assets::replay_css()) + "</style>\n</head>\n<body>\n";
  if (!banner_html.empty()) {
    html += std::string("<div class=\"banner") + (banner_warns ? " differs" : "") + "\" id=\"banner\">" + banner_html + "</div>\n";
  }
  html += "<header class=\"bar\">\n"
          "<div class=\"team left\"><span class=\"swatch\"></span><span id=\"team-left\" class=\"name\"></span></div>\n"
          "<div class=\"centre\"><div id=\"score\" class=\"score\" aria-label=\"score\">0 : 0</div>"
          "<div class=\"clockline\"><span id=\"half\"></span> <span id=\"clock\" class=\"clock\">00:00.0</span> "
          "<span id=\"mode\" class=\"mode\"></span></div></div>\n"
          "<div class=\"team right\"><span id=\"team-right\" class=\"name\"></span><span class=\"swatch\"></span></div>\n"
          "</header>\n";
  html += "<main>\n<div class=\"stage\">\n<canvas id=\"pitch\" aria-label=\"the pitch\"></canvas>\n"
          "<div id=\"tooltip\" class=\"tooltip\" hidden></div>\n"
          "<div class=\"controls\">\n"
          "<button id=\"play\" type=\"button\" title=\"play / pause (space)\">▶ play</button>\n"
          "<label>speed <select id=\"speed\">"
          "<option value=\"0.25\">¼×</option><option value=\"0.5\">½×</option><option value=\"1\" selected>1×</option>"
          "<option value=\"2\">2×</option><option value=\"4\">4×</option><option value=\"8\">8×</option>"
          "<option value=\"16\">16×</option></select></label>\n"
          "<input id=\"scrub\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" step=\"1\" aria-label=\"position in the match\">\n"
          "<span id=\"frame-info\" class=\"frame-info\"></span>\n"
          "</div>\n"
          "<div class=\"timeline-wrap\"><div class=\"timeline-labels\"><span>left agrees</span><span>right agrees</span></div>"
          "<canvas id=\"timeline\" aria-label=\"team-agreement timeline\"></canvas></div>\n"
          "<p class=\"legend\" id=\"legend\"></p>\n"
          "</div>\n"
          "<aside class=\"panel\">\n<h2>Players <span class=\"hint\">hover or click a player</span></h2>\n"
          "<div id=\"ball-info\" class=\"ball-info\"></div>\n"
          "<table id=\"players\"><thead><tr><th>#</th><th>situation</th><th>team action</th></tr></thead><tbody></tbody></table>\n"
          "</aside>\n</main>\n";
  html += "<footer id=\"footer\"></footer>\n";
  html += "<script type=\"application/json\" id=\"record-data\">" + script_json(record) + "</script>\n";
  html += "<script type=\"application/json\" id=\"record-source\">" + script_json(source) + "</script>\n";
  html += "<script>" + inline_script(assets::replay_js()) + "</script>\n</body>\n</html>\n";
  return html;
}

json read_match_record(const std::filesystem::path& file) {
  const json record = base::read_json_file(file, "the match record");
  check_match_record(record, file.string());
  return record;
}

void write_replay(const json& record, const std::string& source, const std::filesystem::path& file) {
  base::write_file_atomically(file, render_replay(record, source));
}

}  // namespace teamtune::reports
