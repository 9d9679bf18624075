// What teamtune serve reads of the database for every poll — the runs, a run's activity,
// its stopping rules — kept until the database changes. A change is told by the file
// itself: every commit writes the database file or its write-ahead log, so their sizes
// and modification times (to the nanosecond) are a stamp that moves with every commit.
// The stamp is taken before reading, so what is kept is never older than its stamp; a
// commit during the read only makes the next request read again.
//
// A poll of a run of 10 000 trials costs a stat() and the JSON then, not the queries over
// the run's trials: what 50 pages following a live run would otherwise cost the tune.
#pragma once

#include <sys/stat.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "db/reader.h"
#include "tuner/run_config.h"

namespace teamtune::serve {

struct DatabaseStamp {
  std::int64_t file_size = -1, file_ns = 0, log_size = -1, log_ns = 0;
  bool operator==(const DatabaseStamp&) const = default;
  // of the file and its "-wal" beside it, now
  static DatabaseStamp of(const std::filesystem::path& file);
};

class StoredState {
 public:
  explicit StoredState(std::filesystem::path file) : file_(std::move(file)) {}

  // The stamp of the database now; what the calls below return is read at it or later.
  DatabaseStamp stamp() const { return DatabaseStamp::of(file_); }

  std::vector<db::RunSummary> runs(const db::Reader& reader, const DatabaseStamp& stamp);
  db::RunActivity activity(const db::Reader& reader, std::int64_t run_id, const DatabaseStamp& stamp);
  // null: a config this build cannot read (the run is then shown without an ETA)
  std::shared_ptr<const tuner::RunConfig> config(const db::Reader& reader, std::int64_t run_id,
                                                 const DatabaseStamp& stamp);

 private:
  // forgets everything kept when `stamp` is not the kept one's; the caller holds mutex_
  void keep_only(const DatabaseStamp& stamp);

  std::filesystem::path file_;
  std::mutex mutex_;
  DatabaseStamp stamp_;
  std::optional<std::vector<db::RunSummary>> runs_;
  std::map<std::int64_t, db::RunActivity> activity_;
  std::map<std::int64_t, std::shared_ptr<const tuner::RunConfig>> configs_;
};

}  // namespace teamtune::serve
