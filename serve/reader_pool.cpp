#include "serve/reader_pool.h"

#include <sys/stat.h>

namespace teamtune::serve {

std::shared_ptr<const db::Reader> ReaderPool::take() {
  struct stat status{};
  // a file that is not there: a fresh Reader says so
  const Identity now = ::stat(file_.c_str(), &status) == 0 ? Identity{status.st_dev, status.st_ino} : Identity{};
  std::unique_ptr<db::Reader> reader;
  {
    const std::lock_guard lock(mutex_);
    if (!(now == identity_)) {
      idle_.clear();
      identity_ = now;
    }
    if (!idle_.empty()) {
      reader = std::move(idle_.back());
      idle_.pop_back();
    }
  }
  if (!reader) reader = std::make_unique<db::Reader>(file_);
  return std::shared_ptr<db::Reader>(reader.release(), [this, now](db::Reader* done) { give_back(done, now); });
}

void ReaderPool::give_back(db::Reader* reader, Identity identity) {
  std::unique_ptr<db::Reader> owned(reader);
  const std::lock_guard lock(mutex_);
  if (identity == identity_ && identity.inode != 0) idle_.push_back(std::move(owned));
}

}  // namespace teamtune::serve
