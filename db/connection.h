// Opening a trial database: every check happens before anything is written
// (docs/SCHEMA.md, "What opening refuses").
//
// Internal to db/: it names SQLiteCpp types, which nothing outside db/ may see.
#pragma once

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Exception.h>
#include <filesystem>
#include <string>

namespace teamtune::db::detail {

enum class OpenMode {
  kRead,   // the file must exist and be a current teamtune database; nothing is created
  kWrite,  // the file is created (or a blank SQLite file initialised) and migrated
};

// How long a connection waits for a lock before SQLITE_BUSY reaches the caller. In WAL
// mode readers never wait for the writer; this covers checkpoints and WAL recovery.
inline constexpr int kBusyTimeoutMs = 10000;

// Opens `file` and returns a connection with WAL, foreign keys and busy_timeout set.
// Throws std::invalid_argument with one line naming the file when it is missing, not a
// SQLite file, another application's SQLite file, of a newer (or, for readers, an older)
// schema version, or in a missing or read-only directory. A file that fails a check is
// left byte for byte as it was: it is only read (its header directly, then through a
// read-only connection) until every check has passed.
SQLite::Database open_database(const std::filesystem::path& file, OpenMode mode);

// Turns a SQLite failure during `what` into an exception naming the file: constraint
// violations and a damaged file (SQLITE_CORRUPT, SQLITE_NOTADB) become
// std::invalid_argument (bad input), anything else std::runtime_error.
[[noreturn]] void rethrow_sqlite_error(const SQLite::Exception& error, const std::filesystem::path& file,
                                       const std::string& what);

}  // namespace teamtune::db::detail
