// Two connections to one database in one process (the tuner keeps a reader beside its
// writer): opening the second must not take away the first one's locks. If it did, the
// next process to open and close the file would take itself for the last user,
// checkpoint and delete the live WAL, and every later commit would go into a deleted file.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "db/reader.h"
#include "db/writer.h"
#include "tests/db/sample_records.h"
#include "tests/db/temp_dir.h"

namespace teamtune::db {
namespace {

using testing::TempDir;

// What another process (the sqlite3 shell, read-write like any other SQLite user; on
// closing, a last connection checkpoints and deletes the WAL) counts in the trials table.
std::string trials_seen_by_another_process(const std::filesystem::path& file) {
  const std::string command = "sqlite3 '" + file.string() + "' 'SELECT count(*) FROM trials'";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return "popen failed";
  char line[64] = {};
  const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
  const int status = ::pclose(pipe);
  if (!read || status != 0) return "sqlite3 failed";
  std::string count = line;
  if (!count.empty() && count.back() == '\n') count.pop_back();
  return count;
}

TEST(TwoConnectionsInOneProcess, AReaderBesideTheWriterKeepsTheWalSafeFromOtherProcesses) {
  const TempDir dir;
  const auto file = dir / "two.db";
  Writer writer(file);
  const RunHandle run = writer.create_or_find_run(sample::run("both", 2));
  writer.record_trial(run.id, sample::trial(1, 2));
  const Reader reader(file);
  EXPECT_EQ(reader.find_run("both")->trial_count, 1);
  // another process opens and closes the database while both connections are open
  EXPECT_EQ(trials_seen_by_another_process(file), "1");
  EXPECT_TRUE(std::filesystem::exists(file.string() + "-wal"));
  // later commits are seen by other processes, i.e. they are in the live WAL
  writer.record_trial(run.id, sample::trial(2, 2));
  EXPECT_EQ(trials_seen_by_another_process(file), "2");
  EXPECT_EQ(reader.find_run("both")->trial_count, 2);
}

}  // namespace
}  // namespace teamtune::db
