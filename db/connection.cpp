#include "db/connection.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <sqlite3.h>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "base/field_error.h"
#include "base/text.h"
#include "db/schema.h"

namespace teamtune::db::detail {
namespace {

namespace fs = std::filesystem;

// The first 100 bytes of every SQLite file (https://www.sqlite.org/fileformat.html).
constexpr std::size_t kHeaderSize = 100;
constexpr char kMagic[] = "SQLite format 3";  // followed by a 0 byte: 16 bytes in all
constexpr std::size_t kUserVersionOffset = 60;
constexpr std::size_t kApplicationIdOffset = 68;

std::string hex32(std::uint32_t value) {
  std::array<char, 11> text{};
  std::snprintf(text.data(), text.size(), "0x%08x", value);
  return text.data();
}

std::uint32_t big_endian_32(const unsigned char* bytes) {
  return (std::uint32_t{bytes[0]} << 24) | (std::uint32_t{bytes[1]} << 16) | (std::uint32_t{bytes[2]} << 8) |
         std::uint32_t{bytes[3]};
}

[[noreturn]] void refuse(const fs::path& file, const std::string& why) {
  throw std::invalid_argument(file.string() + ": " + why);
}

std::string newer_schema(int version) {
  return "schema version " + std::to_string(version) + " is newer than this teamtune's " +
         std::to_string(schema_version()) + "; use a newer teamtune";
}

std::string foreign_application(std::uint32_t application_id) {
  return "a SQLite database of another application (application_id " + hex32(application_id) +
         ", teamtune's is " + hex32(kApplicationId) + "); not opened";
}

std::string version_zero() {
  return "teamtune's application_id but schema version 0: not a database teamtune wrote (its user_version was "
         "changed); not opened";
}

// The directory must exist and be writable for the database, its -wal and its -shm.
void check_directory(const fs::path& file) {
  const fs::path directory = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code error;
  const fs::file_status status = fs::status(directory, error);
  if (!fs::exists(status)) refuse(file, "directory " + directory.string() + " does not exist");
  if (!fs::is_directory(status)) refuse(file, directory.string() + " is not a directory");
  // access() asks the kernel with the real permissions, read-only mounts included
  if (::access(directory.c_str(), W_OK | X_OK) != 0) {
    refuse(file, "directory " + directory.string() + " is not writable (" + std::strerror(errno) +
                     "); SQLite keeps its -wal and -shm files beside the database");
  }
}

// A database given as a symbolic link is the file it leads to, as for the sqlite3 shell
// (SQLite keeps the -wal and -shm beside that file). The file itself is opened by that
// name: the raw header read below goes through SQLite's OS layer, which does not follow a
// link. A link to nothing is refused before anything is created: a writer would make the
// file it points at and leave it behind.
fs::path followed_link(const fs::path& file) {
  std::error_code error;
  if (!fs::is_symlink(fs::symlink_status(file, error))) return file;
  const fs::path target = fs::canonical(file, error);
  if (!error) return target;
  if (error.value() == ELOOP) refuse(file, "a symbolic link that loops; not opened");
  refuse(file, "a symbolic link to " + base::shortened(fs::read_symlink(file, error).string(), 100) +
                   ", which does not exist; not opened (give the database file itself)");
}

// kSqlite: a SQLite header that passed the raw checks; the rest is asked through SQLite
enum class Contents { kMissing, kBlank, kSqlite };

// Up to header.size() bytes from the start of the file, read as plain bytes through
// SQLite's OS layer (no connection, no lock, no journal). Not through a descriptor of our
// own: closing any descriptor of a file drops all POSIX locks this process holds on it
// (fcntl semantics), so a plain read while another connection of this process is open
// (the tuner opens a reader beside its writer) would silently take away that connection's
// locks, and another process could then checkpoint and delete the live WAL. SQLite's unix
// layer keeps such a descriptor open until the locks are released.
std::size_t read_header(const fs::path& file, std::array<unsigned char, kHeaderSize>& header) {
  sqlite3_vfs* vfs = sqlite3_vfs_find(nullptr);
  std::vector<std::max_align_t> storage(static_cast<std::size_t>(vfs->szOsFile) / sizeof(std::max_align_t) + 1);
  auto* handle = reinterpret_cast<sqlite3_file*>(storage.data());
  int opened_as = 0;
  const std::string name = file.string();
  if (vfs->xOpen(vfs, name.c_str(), handle, SQLITE_OPEN_READONLY | SQLITE_OPEN_MAIN_DB, &opened_as) != SQLITE_OK) {
    refuse(file, std::string("cannot read: ") + std::strerror(errno));
  }
  sqlite3_int64 size = 0;
  int result = handle->pMethods->xFileSize(handle, &size);
  const auto length = static_cast<std::size_t>(std::clamp<sqlite3_int64>(size, 0, kHeaderSize));
  if (result == SQLITE_OK && length > 0) {
    result = handle->pMethods->xRead(handle, header.data(), static_cast<int>(length), 0);
  }
  handle->pMethods->xClose(handle);
  if (result != SQLITE_OK) refuse(file, "cannot read (SQLite error " + std::to_string(result) + ")");
  return length;
}

// What the raw header says, read as plain bytes so a foreign file is never opened as a
// database by SQLite at all. The header can lag behind a live WAL, so only facts that
// never change once written are decided here (not SQLite, another application, a newer
// version).
Contents check_header(const fs::path& file) {
  std::error_code error;
  const fs::file_status status = fs::status(file, error);
  if (!fs::exists(status)) return Contents::kMissing;
  if (fs::is_directory(status)) refuse(file, "a directory, not a database file");
  // a FIFO would block the read below, a device (/dev/null) reads as blank
  if (!fs::is_regular_file(status)) refuse(file, "not a regular file, so not a database file");
  std::array<unsigned char, kHeaderSize> header{};
  const std::size_t length = read_header(file, header);
  if (length == 0) return Contents::kBlank;
  if (length < kHeaderSize || std::memcmp(header.data(), kMagic, sizeof kMagic) != 0) {
    refuse(file, "not a SQLite database (no SQLite header); not opened");
  }
  const std::uint32_t application_id = big_endian_32(header.data() + kApplicationIdOffset);
  const auto user_version = static_cast<int>(big_endian_32(header.data() + kUserVersionOffset));
  if (application_id != 0 && application_id != kApplicationId) refuse(file, foreign_application(application_id));
  if (application_id == kApplicationId && user_version > schema_version()) refuse(file, newer_schema(user_version));
  // teamtune sets both in one transaction: its id with version 0 was never written by it
  if (application_id == kApplicationId && user_version == 0) refuse(file, version_zero());
  return Contents::kSqlite;
}

// The same questions through a read-only connection, which also sees what a live WAL
// holds. A blank file (no tables, no application id) passes for writing only.
void check_through_sqlite(const fs::path& file, OpenMode mode, SQLite::Database& database) {
  const auto application_id = static_cast<std::uint32_t>(database.execAndGet("PRAGMA application_id").getInt64());
  const int user_version = database.execAndGet("PRAGMA user_version").getInt();
  const int tables = database.execAndGet("SELECT count(*) FROM sqlite_schema").getInt();
  if (application_id == 0) {
    if (tables > 0) {
      refuse(file, "a SQLite database of another application (" + std::to_string(tables) +
                       " schema objects, no teamtune application_id); not opened");
    }
    if (mode == OpenMode::kRead) refuse(file, "an empty SQLite database, not yet a teamtune database");
    return;
  }
  if (application_id != kApplicationId) refuse(file, foreign_application(application_id));
  if (user_version > schema_version()) refuse(file, newer_schema(user_version));
  // (as in check_header, for a change still in the WAL)
  if (user_version == 0) refuse(file, version_zero());
  if (mode == OpenMode::kRead && user_version < schema_version()) {
    refuse(file, "schema version " + std::to_string(user_version) + " is older than this teamtune's " +
                     std::to_string(schema_version()) + "; opening it with a writing command upgrades it");
  }
}

// Writing into a damaged file can spread the damage, so a writer checks the whole file
// first (some seconds per GB, before hours of tuning); readers meet damage only on the
// pages they read (rethrow_sqlite_error).
void check_not_damaged(const fs::path& file, SQLite::Database& database) {
  std::string verdict = database.execAndGet("PRAGMA integrity_check(1)").getString();
  if (verdict != "ok") {
    // its first problem, e.g. "*** in database main ***\nOn tree page 3 cell 0: ...", on one line
    std::replace(verdict.begin(), verdict.end(), '\n', ' ');
    refuse(file, "the database is damaged (PRAGMA integrity_check: " + base::shortened(verdict, 200) +
                     "); nothing was written to it; `sqlite3 " + file.string() + " .recover` saves what it can");
  }
}

void set_connection_pragmas(SQLite::Database& database) {
  database.exec("PRAGMA foreign_keys = ON");
  database.setBusyTimeout(kBusyTimeoutMs);
}

// A file: URI for SQLite (https://www.sqlite.org/uri.html), the path percent-encoded.
std::string file_uri(const fs::path& file, const char* query) {
  std::string uri = "file:";
  for (const unsigned char c : file.string()) {
    if (c == '%' || c == '?' || c == '#' || c < 0x21 || c > 0x7e) {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", c);
      uri += escaped;
    } else {
      uri += static_cast<char>(c);
    }
  }
  return uri + "?" + query;
}

// A read-only connection for the checks (and, when reading, for the queries). A WAL
// database needs FILE-shm beside it; when a cleanly closed database (no FILE-wal) lies in
// a directory we may not write, SQLite cannot create one, and the file is read as
// immutable instead: complete, since nothing is left in a WAL.
SQLite::Database open_read_only(const fs::path& file) {
  try {
    SQLite::Database database(file, SQLite::OPEN_READONLY, kBusyTimeoutMs);
    database.execAndGet("PRAGMA application_id");
    return database;
  } catch (const SQLite::Exception& error) {
    const fs::path directory = file.has_parent_path() ? file.parent_path() : fs::path(".");
    std::error_code ignored;
    if (fs::exists(file.string() + "-wal", ignored) || ::access(directory.c_str(), W_OK) == 0) throw;
    return SQLite::Database(file_uri(file, "immutable=1"), SQLite::OPEN_READONLY | SQLite::OPEN_URI, kBusyTimeoutMs);
  }
}

void check_writable(const fs::path& file, Contents contents) {
  check_directory(file);
  if (contents != Contents::kMissing && ::access(file.c_str(), W_OK) != 0) {
    refuse(file, std::string("the database file is not writable (") + std::strerror(errno) + ")");
  }
}

}  // namespace

[[noreturn]] void rethrow_sqlite_error(const SQLite::Exception& error, const fs::path& file, const std::string& what) {
  const std::string message = file.string() + ": " + what + ": " + error.what();
  const int primary = error.getErrorCode() & 0xff;
  if (primary == SQLITE_CONSTRAINT) throw std::invalid_argument(message);
  // a failure outside the code, not a bug: SQLite rolled the transaction back, so every
  // earlier commit is intact and the same command can go on once there is space
  if (primary == SQLITE_FULL) {
    throw base::Failure(file.string() + ": the disk is full (" + what + ": " + error.what() +
                        "); everything committed before is kept: free some space and run the command again");
  }
  // a damaged file is bad input, like any other unreadable one; SQLite has not changed it
  if (primary == SQLITE_CORRUPT || primary == SQLITE_NOTADB) {
    throw std::invalid_argument(file.string() + ": the database is damaged (" + what + ": " + error.what() +
                                "); `sqlite3 " + file.string() +
                                " 'PRAGMA integrity_check'` lists the damage, `.recover` saves what it can");
  }
  throw std::runtime_error(message);
}

SQLite::Database open_database(const fs::path& given, OpenMode mode) {
  const fs::path file = followed_link(given);
  const Contents header = check_header(file);
  if (mode == OpenMode::kRead) {
    if (header == Contents::kMissing) refuse(file, "no such database file");
    if (header == Contents::kBlank) refuse(file, "an empty file, not a teamtune database");
  } else {
    // permissions are checked before SQLite touches the file at all
    check_writable(file, header);
  }
  // a process killed while writing can leave a hot journal (or a WAL that needs
  // recovery); only a connection that may write can roll it back to the last commit
  bool unfinished_write = false;
  if (header == Contents::kSqlite) {
    try {
      SQLite::Database probe = open_read_only(file);
      check_through_sqlite(file, mode, probe);
      if (mode == OpenMode::kWrite) check_not_damaged(file, probe);
      if (mode == OpenMode::kRead) {
        set_connection_pragmas(probe);
        // belt and braces: the connection is read-only, and SQL cannot write through it either
        probe.exec("PRAGMA query_only = ON");
        return probe;
      }
    } catch (const SQLite::Exception& error) {
      const int code = error.getExtendedErrorCode();
      unfinished_write = code == SQLITE_READONLY_ROLLBACK || code == SQLITE_READONLY_RECOVERY;
      if (!unfinished_write) refuse(file, std::string("cannot read it as a SQLite database: ") + error.what());
      if (mode == OpenMode::kRead) {
        refuse(file, "holds a write that was cut off (a process died while writing); only a writing command "
                     "(e.g. teamtune tune) can roll it back to the last commit; not opened");
      }
    }
  }
  try {
    SQLite::Database database(file, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE, kBusyTimeoutMs);
    set_connection_pragmas(database);
    // the first read rolls the cut-off write back; then the same checks as above
    if (unfinished_write) {
      check_through_sqlite(file, mode, database);
      check_not_damaged(file, database);
    }
    // WAL lets readers query while the tuner commits (the writer sets synchronous)
    const std::string journal = database.execAndGet("PRAGMA journal_mode = WAL").getString();
    if (journal != "wal") refuse(file, "SQLite cannot use WAL mode here (journal_mode stays " + journal + ")");
    migrate(database, file);
    return database;
  } catch (const SQLite::Exception& error) {
    rethrow_sqlite_error(error, file, "cannot open for writing");
  }
}

}  // namespace teamtune::db::detail
