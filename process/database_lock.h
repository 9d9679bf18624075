// The coordinator's claim on a trial database: one writing teamtune process at a time.
#pragma once

#include <filesystem>

namespace teamtune::process {

// Held while a tune or validate writes: a second one on the same file is refused instead
// of interleaving with it. flock() locks are separate from the POSIX locks SQLite uses;
// create it after the database connections and destroy it after them, because closing
// any descriptor of the file drops the process's POSIX locks on it.
class DatabaseLock {
 public:
  // @throws std::invalid_argument when another process holds it.
  explicit DatabaseLock(const std::filesystem::path& file);
  ~DatabaseLock();
  DatabaseLock(const DatabaseLock&) = delete;
  DatabaseLock& operator=(const DatabaseLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace teamtune::process
