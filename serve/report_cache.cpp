#include "serve/report_cache.h"

#include <time.h>

#include <chrono>
#include <stdexcept>
#include <string_view>

namespace teamtune::serve {

namespace {

double thread_cpu_seconds() {
  timespec now{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// where the status line goes: no page holds it otherwise (its characters are not text)
constexpr std::string_view kStatusMark = "\x01status\x01";
}  // namespace

std::shared_ptr<const DeflatedPart> PageTail::deflated(std::string_view text) {
  const std::lock_guard lock(mutex_);
  if (!part_ || text != text_) {
    part_ = std::make_shared<const DeflatedPart>(deflate_part(text));
    text_ = text;
  }
  return part_;
}

RunReport::RunReport(nlohmann::json data, std::string script, std::shared_ptr<PageTail> tail)
    : data_(std::move(data)),
      text_(data_.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)),
      script_(std::move(script)),
      tail_(std::move(tail)) {}

void RunReport::render() const {
  std::call_once(rendered_, [this] {
    const reports::ServedPage served{script_, std::string(kStatusMark)};
    const std::string page = reports::render_report(data_, &served);
    const std::size_t mark = page.find(kStatusMark);
    if (mark == std::string::npos) throw std::logic_error("the served report has no status line");
    before_status_ = page.substr(0, mark);
    after_status_ = page.substr(mark + kStatusMark.size());
  });
}

std::string RunReport::page(const std::string& status_line) const {
  render();
  return before_status_ + status_line + after_status_;
}

const std::string& RunReport::text_gzip() const {
  std::call_once(text_compressed_, [this] { text_gzip_ = gzip(text_); });
  return text_gzip_;
}

std::string RunReport::page_gzip(const std::string& status_line) const {
  render();
  std::call_once(page_compressed_, [this] {
    before_status_gzip_ = deflate_part(before_status_);
    // the shared end: everything after the data island (whose JSON never holds "</script>")
    const std::string_view after = after_status_;
    const std::size_t island = after.find("id=\"report-data\"");
    constexpr std::string_view kIslandEnd = "</script>\n";
    const std::size_t island_end = island == std::string_view::npos ? island : after.find(kIslandEnd, island);
    const std::size_t split = island_end == std::string_view::npos ? after.size() : island_end + kIslandEnd.size();
    own_after_status_gzip_ = deflate_part(after.substr(0, split));
    tail_gzip_ = tail_ ? tail_->deflated(after.substr(split))
                       : std::make_shared<const DeflatedPart>(deflate_part(after.substr(split)));
  });
  const DeflatedPart line = deflate_part(status_line);
  return gzip_joined({&before_status_gzip_, &line, &own_after_status_gzip_, tail_gzip_.get()});
}

std::shared_ptr<const RunReport> ReportCache::get(const db::Reader& reader, const db::RunSummary& run,
                                                  const reports::ReportOptions& options, const DatabaseStamp& stamp) {
  std::shared_future<std::shared_ptr<const RunReport>> unchanged;
  {
    const std::lock_guard lock(mutex_);
    const auto found = entries_.find(run.id);
    if (found != entries_.end() && found->second.stamp == stamp) {
      found->second.used = ++clock_;
      unchanged = found->second.report;
    }
  }
  if (unchanged.valid()) return unchanged.get();  // waited for outside the lock
  const std::optional<std::string> version = reader.run_version(run.id);
  if (!version) throw std::invalid_argument(reader.file().string() + ": run " + std::to_string(run.id) + " vanished");
  std::promise<std::shared_ptr<const RunReport>> computing;
  std::shared_future<std::shared_ptr<const RunReport>> kept;
  {
    const std::lock_guard lock(mutex_);
    const auto found = entries_.find(run.id);
    const bool throttled = found != entries_.end() && run.status == db::RunStatus::kRunning &&
                           steady_seconds() - found->second.computed_at < cost_factor_ * found->second.cost;
    if (found != entries_.end() && (found->second.version == *version || throttled)) {
      // the same run, or a live one computed too recently: the kept data, confirmed at
      // this stamp so that the version is read once per commit, not once per request
      found->second.used = ++clock_;
      found->second.stamp = stamp;
      kept = found->second.report;
    } else {
      entries_[run.id] = {stamp, *version, computing.get_future().share(), ++clock_};
      while (entries_.size() > runs_kept_) {
        auto oldest = entries_.begin();
        for (auto it = entries_.begin(); it != entries_.end(); ++it) {
          if (it->second.used < oldest->second.used) oldest = it;
        }
        entries_.erase(oldest);
      }
    }
  }
  if (kept.valid()) return kept.get();  // rethrows what its computation threw
  try {
    reports::ReportOptions one = options;
    one.runs = {run.name};
    const double cpu_before = thread_cpu_seconds();
    auto report = std::make_shared<const RunReport>(reports::report_data(reader, one), page_script_, page_tail_);
    const double cost = thread_cpu_seconds() - cpu_before;
    computing.set_value(report);
    {
      const std::lock_guard lock(mutex_);
      const auto found = entries_.find(run.id);
      if (found != entries_.end() && found->second.version == *version) {
        found->second.computed_at = steady_seconds();
        found->second.cost = cost;
      }
    }
    return report;
  } catch (...) {
    computing.set_exception(std::current_exception());
    // not kept: the next request computes it again
    const std::lock_guard lock(mutex_);
    const auto found = entries_.find(run.id);
    if (found != entries_.end() && found->second.version == *version) entries_.erase(found);
    throw;
  }
}

}  // namespace teamtune::serve
