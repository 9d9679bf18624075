// The guard every prepared statement of db/ is used through.
//
// Internal to db/: it names SQLiteCpp types, which nothing outside db/ may see.
#pragma once

#include <SQLiteCpp/Statement.h>

namespace teamtune::db::detail {

// Resets a reused statement when its use ends, however it ends (a result read to the
// end, an early return, an exception): a statement left mid-step would keep a read
// snapshot open, and its next use would fail.
class Use {
 public:
  explicit Use(SQLite::Statement& statement) : statement_(statement) {}
  ~Use() { statement_.tryReset(); }
  Use(const Use&) = delete;
  Use& operator=(const Use&) = delete;
  SQLite::Statement* operator->() const { return &statement_; }
  SQLite::Statement& operator*() const { return statement_; }

 private:
  SQLite::Statement& statement_;
};

}  // namespace teamtune::db::detail
