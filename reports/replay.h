// The match replay viewer (docs/REPORTS.md): one self-contained HTML page
// with a canvas that plays a match record (docs/FILE-FORMATS.md, version 1).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace teamtune::reports {

// The match record versions this viewer plays.
inline constexpr int kReplayRecordVersion = 1;

// Checks that `record` is a match record the viewer can play: format, version (a newer
// one is refused), the name tables and frames of the documented width.
// @throws std::invalid_argument naming `source` and the key at fault.
void check_match_record(const nlohmann::json& record, const std::string& source);

// The page playing `record`; `source` names it in the title (e.g. the record's file name).
// `banner_html` (markup, already escaped) goes above the viewer: teamtune serve's line on
// how the replay compares with the stored match, shown as a warning when `banner_warns`.
std::string render_replay(const nlohmann::json& record, const std::string& source, const std::string& banner_html = "",
                          bool banner_warns = false);

// Reads a match record file (docs/FILE-FORMATS.md) and checks it (check_match_record).
// @throws std::invalid_argument naming the file: missing, not JSON (with the position), not a
// record the viewer can play (with the key at fault).
nlohmann::json read_match_record(const std::filesystem::path& file);

// check_match_record + render_replay, written atomically to `file`.
void write_replay(const nlohmann::json& record, const std::string& source, const std::filesystem::path& file);

}  // namespace teamtune::reports
