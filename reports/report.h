// The HTML report of a trial database (docs/REPORTS.md): one self-contained
// file that opens offline and never fetches anything.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "db/reader.h"
#include "db/records.h"

namespace teamtune::reports {

// Weights a run's best trial is shown beside in the heatmap.
struct ReferenceWeights {
  std::vector<db::TrialParam> values;
  std::string source;  // said under the heatmap, e.g. "the built-in default weights"
};

// Above this many trials a run's convergence chart is drawn on a canvas and without
// per-trial error bars (each trial's standard error stays in its tooltip): thousands of
// SVG nodes and error bars would slow the page and only grey the chart.
inline constexpr int kManyTrials = 1500;

struct ReportOptions {
  std::vector<std::string> runs;  // by name, or id when no run has that name; empty: every run
  int top_trials = 10;            // rows of the top-trials table (>= 1)
  // The heatmap's rows and columns in catalogue order (the caller passes the evaluator's
  // name tables: app/report_command.cpp); names the data has beyond them follow
  // alphabetically, names it lacks are left out.
  std::vector<std::string> situation_order;
  std::vector<std::string> goal_order;
  // The default weights, for runs whose 'default' validation stores none.
  std::optional<ReferenceWeights> default_weights;
  std::string generated_at;  // shown in the header (ISO 8601); empty: not shown
};

// Everything the page shows, as the JSON object it embeds (docs/REPORTS.md, "The data").
// Each run is read as of its trial count at the start, so a run the tuner is still
// writing appears consistently up to that trial.
// @throws std::invalid_argument naming the database and the run when a run is not found.
nlohmann::json report_data(const db::Reader& reader, const ReportOptions& options);

// What a page served by `teamtune serve` adds to the report: a script of its own, which
// may fetch from the server that served the page (its only requests, all to that origin),
// and a status line at the top.
struct ServedPage {
  std::string script;       // inlined after the report's own script
  std::string status_html;  // the top of <main>, escaped by the caller
};

// The page for report_data()'s object; `served` null: the self-contained file, which
// makes no requests at all.
std::string render_report(const nlohmann::json& data, const ServedPage* served = nullptr);

struct WrittenReport {
  int runs = 0;
  int trials = 0;
  std::uintmax_t bytes = 0;
};

// report_data + render_report, written atomically to `file`.
// @throws std::invalid_argument naming the file when it cannot be written.
WrittenReport write_report(const db::Reader& reader, const ReportOptions& options, const std::filesystem::path& file);

}  // namespace teamtune::reports
