// The database connections of teamtune serve, kept between requests. Opening a db::Reader
// checks the file and prepares its statements, which cost more than answering a poll;
// a kept one answers as a fresh one would, since each of its reads takes its own
// snapshot of the newest commit. A request takes one that no other request holds (a
// Reader serves one thread at a time), and gives it back when done.
//
// A database replaced by another file (a new inode at the path) drops every kept
// connection: the next request opens the new file, and says so if it is not teamtune's.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

#include "db/reader.h"

namespace teamtune::serve {

class ReaderPool {
 public:
  explicit ReaderPool(std::filesystem::path file) : file_(std::move(file)) {}

  // A reader of the file, given back when the pointer is let go (before the pool ends).
  // @throws std::invalid_argument naming the file when it does not open as teamtune's.
  std::shared_ptr<const db::Reader> take();

 private:
  struct Identity {
    dev_t device = 0;
    ino_t inode = 0;
    bool operator==(const Identity&) const = default;
  };
  void give_back(db::Reader* reader, Identity identity);

  std::filesystem::path file_;
  std::mutex mutex_;
  Identity identity_;  // of the file the idle readers read
  std::vector<std::unique_ptr<db::Reader>> idle_;
};

}  // namespace teamtune::serve
