// The report data of runs (reports::report_data), computed once per version of a run
// (db::Reader::run_version) and shared by every request for it: a finished run's page
// costs one computation however often it is opened, and a live run's one per new trial
// however many pages follow it — the polling pages never compete with the tune for more.
//
// A long run costs a second or more of CPU per computation, and a live one changes with
// every trial: while a run is running, its data is computed again only once
// kCostFactor times its last computation's CPU time has passed since (a run of 10 000
// trials every few minutes, a short one every poll), so following a live run costs the
// machine at most 1 / kCostFactor of a core. A run that is not running is always current.
#pragma once

#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "db/reader.h"
#include "reports/report.h"
#include "serve/encoding.h"
#include "serve/stored_state.h"

namespace teamtune::serve {

// The end every run page of a server shares (the chart libraries and the pages' scripts,
// about 1 MB), compressed once for all of them.
class PageTail {
 public:
  // `text` compressed: the kept part while the text is the kept one's
  std::shared_ptr<const DeflatedPart> deflated(std::string_view text);

 private:
  std::mutex mutex_;
  std::string text_;
  std::shared_ptr<const DeflatedPart> part_;
};

class RunReport {
 public:
  // `tail`: where the page's shared end is compressed (nullptr: by this report alone)
  RunReport(nlohmann::json data, std::string script, std::shared_ptr<PageTail> tail = nullptr);
  const nlohmann::json& data() const { return data_; }
  // the same as JSON text, as /api/runs/ID sends it
  const std::string& text() const { return text_; }
  // text() gzipped (serve/encoding.h), compressed the first time it is asked for
  const std::string& text_gzip() const;
  // The run's served page (reports::render_report with the script given to the cache)
  // with `status_line` at its top: rendered once, then only the line changes.
  std::string page(const std::string& status_line) const;
  // the same gzipped: the page around the line is compressed once (its shared end once
  // per server), the line per request
  std::string page_gzip(const std::string& status_line) const;

 private:
  void render() const;

  nlohmann::json data_;
  std::string text_;
  std::string script_;
  mutable std::once_flag rendered_;
  mutable std::string before_status_;
  mutable std::string after_status_;
  mutable std::once_flag text_compressed_;
  mutable std::string text_gzip_;
  std::shared_ptr<PageTail> tail_;
  mutable std::once_flag page_compressed_;
  mutable DeflatedPart before_status_gzip_;
  mutable DeflatedPart own_after_status_gzip_;  // the page after the line up to its shared end
  mutable std::shared_ptr<const DeflatedPart> tail_gzip_;
};

class ReportCache {
 public:
  static constexpr double kCostFactor = 100;

  // `page_script`: what a run's served page carries (reports::ServedPage::script)
  explicit ReportCache(std::string page_script, std::size_t runs_kept = 8, double cost_factor = kCostFactor)
      : page_script_(std::move(page_script)), runs_kept_(runs_kept), cost_factor_(cost_factor) {}

  // The run's report data with `options` (whose `runs` it sets to the run), computed when
  // the run changed since the kept one; requests that ask while it is computed wait for it.
  // @throws what report_data throws (nothing is kept then).
  // `stamp`: the database's at the start of the request; while it is the one the kept
  // data was last confirmed at, the run's version is not even read.
  std::shared_ptr<const RunReport> get(const db::Reader& reader, const db::RunSummary& run,
                                       const reports::ReportOptions& options, const DatabaseStamp& stamp);

 private:
  struct Entry {
    DatabaseStamp stamp;
    std::string version;
    std::shared_future<std::shared_ptr<const RunReport>> report;
    long used = 0;
    double computed_at = 0;  // s on the steady clock, when its computation ended
    double cost = 0;         // s of CPU that computation took
  };
  std::string page_script_;
  std::shared_ptr<PageTail> page_tail_ = std::make_shared<PageTail>();
  std::size_t runs_kept_;
  double cost_factor_;
  std::mutex mutex_;
  std::map<std::int64_t, Entry> entries_;
  long clock_ = 0;
};

}  // namespace teamtune::serve
