#include "serve/stored_state.h"

#include <stdexcept>

#include "tuner/stored_run.h"

namespace teamtune::serve {

DatabaseStamp DatabaseStamp::of(const std::filesystem::path& file) {
  DatabaseStamp stamp;
  struct stat status{};
  if (::stat(file.c_str(), &status) == 0) {
    stamp.file_size = status.st_size;
    stamp.file_ns = status.st_mtim.tv_sec * 1'000'000'000LL + status.st_mtim.tv_nsec;
  }
  const std::string log = file.string() + "-wal";
  if (::stat(log.c_str(), &status) == 0) {
    stamp.log_size = status.st_size;
    stamp.log_ns = status.st_mtim.tv_sec * 1'000'000'000LL + status.st_mtim.tv_nsec;
  }
  return stamp;
}

void StoredState::keep_only(const DatabaseStamp& stamp) {
  if (stamp == stamp_) return;
  stamp_ = stamp;
  runs_.reset();
  activity_.clear();
  configs_.clear();
}

std::vector<db::RunSummary> StoredState::runs(const db::Reader& reader, const DatabaseStamp& stamp) {
  {
    const std::lock_guard lock(mutex_);
    keep_only(stamp);
    if (runs_) return *runs_;
  }
  std::vector<db::RunSummary> read = reader.runs();
  const std::lock_guard lock(mutex_);
  if (stamp == stamp_) runs_ = read;
  return read;
}

db::RunActivity StoredState::activity(const db::Reader& reader, std::int64_t run_id, const DatabaseStamp& stamp) {
  {
    const std::lock_guard lock(mutex_);
    keep_only(stamp);
    const auto found = activity_.find(run_id);
    if (found != activity_.end()) return found->second;
  }
  db::RunActivity read = reader.activity(run_id);
  const std::lock_guard lock(mutex_);
  if (stamp == stamp_) activity_[run_id] = read;
  return read;
}

std::shared_ptr<const tuner::RunConfig> StoredState::config(const db::Reader& reader, std::int64_t run_id,
                                                           const DatabaseStamp& stamp) {
  {
    const std::lock_guard lock(mutex_);
    keep_only(stamp);
    const auto found = configs_.find(run_id);
    if (found != configs_.end()) return found->second;
  }
  std::shared_ptr<const tuner::RunConfig> read;
  try {
    read = std::make_shared<const tuner::RunConfig>(tuner::stored_run_config(reader, run_id));
  } catch (const std::invalid_argument&) {
    // a config this build cannot read
  }
  const std::lock_guard lock(mutex_);
  if (stamp == stamp_) configs_[run_id] = read;
  return read;
}

}  // namespace teamtune::serve
