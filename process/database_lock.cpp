#include "process/database_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace teamtune::process {

DatabaseLock::DatabaseLock(const std::filesystem::path& file) {
  fd_ = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw std::invalid_argument(file.string() + ": cannot open (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    throw std::invalid_argument(file.string() +
                                ": another teamtune process is writing this database (a tune or validate in "
                                "progress); wait for it to end");
  }
}

DatabaseLock::~DatabaseLock() { ::close(fd_); }

}  // namespace teamtune::process
