// The report data of runs (reports::report_data), computed once per version of a run
// (db::Reader::run_version) and shared by every request for it: a finished run's page
// costs one computation however often it is opened, and a live run's one per new trial
// however many pages follow it — the polling pages never compete with the tune for more.
#pragma once

#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "db/reader.h"
#include "reports/report.h"

namespace teamtune::serve {

class RunReport {
 public:
  RunReport(nlohmann::json data, std::string script);
  const nlohmann::json& data() const { return data_; }
  // the same as JSON text, as /api/runs/ID sends it
  const std::string& text() const { return text_; }
  // The run's served page (reports::render_report with the script given to the cache)
  // with `status_line` at its top: rendered once, then only the line changes.
  std::string page(const std::string& status_line) const;

 private:
  nlohmann::json data_;
  std::string text_;
  std::string script_;
  mutable std::once_flag rendered_;
  mutable std::string before_status_;
  mutable std::string after_status_;
};

class ReportCache {
 public:
  // `page_script`: what a run's served page carries (reports::ServedPage::script)
  explicit ReportCache(std::string page_script, std::size_t runs_kept = 8)
      : page_script_(std::move(page_script)), runs_kept_(runs_kept) {}

  // The run's report data with `options` (whose `runs` it sets to the run), computed when
  // the run changed since the kept one; requests that ask while it is computed wait for it.
  // @throws what report_data throws (nothing is kept then).
  std::shared_ptr<const RunReport> get(const db::Reader& reader, const db::RunSummary& run,
                                       const reports::ReportOptions& options);

 private:
  struct Entry {
    std::string version;
    std::shared_future<std::shared_ptr<const RunReport>> report;
    long used = 0;
  };
  std::string page_script_;
  std::size_t runs_kept_;
  std::mutex mutex_;
  std::map<std::int64_t, Entry> entries_;
  long clock_ = 0;
};

}  // namespace teamtune::serve
