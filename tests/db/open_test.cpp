// Opening a trial database: what is refused, with one line naming the file, and that a
// refused file is left exactly as it was (docs/SCHEMA.md, issue 5 "Must show").
#include <SQLiteCpp/Database.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>

#include "base/field_error.h"
#include "db/reader.h"
#include "db/schema.h"
#include "db/writer.h"
#include "tests/db/sample_records.h"
#include "tests/db/temp_dir.h"

namespace teamtune::db {
namespace {

using testing::directory_listing;
using testing::file_bytes;
using testing::TempDir;
using testing::write_bytes;

// The message of the std::invalid_argument `open` throws ("" if it throws nothing).
template <typename Open>
std::string refusal(Open open) {
  try {
    open();
  } catch (const std::invalid_argument& error) {
    return error.what();
  }
  return "";
}

class OpenTest : public ::testing::Test {
 protected:
  // Both kinds of connection refuse `file` with a message naming it and containing
  // `why`; afterwards the file and its directory are exactly as before.
  void expect_refused(const std::filesystem::path& file, const std::string& why) {
    const std::string before = file_bytes(file);
    const auto listing = directory_listing(file.parent_path());
    for (const bool writing : {true, false}) {
      const std::string message = writing ? refusal([&] { Writer writer(file); }) : refusal([&] { Reader reader(file); });
      const char* who = writing ? "Writer" : "Reader";
      EXPECT_EQ(message.rfind(file.string() + ": ", 0), 0U) << who << ": " << message;
      EXPECT_NE(message.find(why), std::string::npos) << who << ": " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << who << ": one line: " << message;
      EXPECT_TRUE(file_bytes(file) == before) << who << " changed " << file;
      EXPECT_EQ(directory_listing(file.parent_path()), listing) << who << " created files beside " << file;
    }
  }

  TempDir dir_;
};

TEST_F(OpenTest, ANewDatabaseCarriesTheTeamtuneHeaderAndWal) {
  const auto file = dir_ / "new.db";
  { Writer writer(file); }
  SQLite::Database raw(file.string(), SQLite::OPEN_READONLY);
  EXPECT_EQ(static_cast<std::uint32_t>(raw.execAndGet("PRAGMA application_id").getInt64()), detail::kApplicationId);
  EXPECT_EQ(raw.execAndGet("PRAGMA user_version").getInt(), detail::schema_version());
  EXPECT_EQ(raw.execAndGet("PRAGMA journal_mode").getString(), "wal");
  for (const char* table : {"runs", "trials", "trial_params", "matches", "validations", "events", "learning_runs",
                            "learning_episodes"}) {
    EXPECT_TRUE(raw.tableExists(table)) << table;
  }
}

TEST_F(OpenTest, AnExistingDatabaseReopensForWritingAndReading) {
  const auto file = dir_ / "again.db";
  {
    Writer writer(file);
    writer.create_or_find_run(sample::run("first", 2));
  }
  {
    Writer writer(file);
    EXPECT_FALSE(writer.create_or_find_run(sample::run("first", 2)).created);
  }
  EXPECT_EQ(Reader(file).runs().size(), 1U);
}

TEST_F(OpenTest, AFileThatIsNotSqliteIsRefused) {
  const auto text = dir_ / "notes.db";
  write_bytes(text, "these are my notes, not a database\n");
  expect_refused(text, "not a SQLite database");

  const auto binary = dir_ / "random.db";
  std::string noise;
  sample::SplitMix64 random(5);
  for (int i = 0; i < 8192; ++i) noise += static_cast<char>(random.next() & 0xff);
  write_bytes(binary, noise);
  expect_refused(binary, "not a SQLite database");
}

TEST_F(OpenTest, ATruncatedSqliteHeaderIsRefused) {
  const auto file = dir_ / "truncated.db";
  write_bytes(file, std::string("SQLite format 3\0", 16) + std::string(20, '\x01'));
  expect_refused(file, "not a SQLite database");
}

TEST_F(OpenTest, AnotherApplicationsSqliteFileIsRefused) {
  // the usual case: no application_id, but tables of its own
  const auto plain = dir_ / "photos.db";
  {
    SQLite::Database other(plain.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    other.exec("CREATE TABLE photos (id INTEGER PRIMARY KEY, path TEXT); INSERT INTO photos (path) VALUES ('a.jpg')");
  }
  expect_refused(plain, "another application");

  // an application that sets its own id, in WAL mode like ours
  const auto branded = dir_ / "fossil.db";
  {
    SQLite::Database other(branded.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    other.exec("PRAGMA journal_mode = WAL; PRAGMA application_id = 252006673; CREATE TABLE blob (rid INTEGER)");
  }
  expect_refused(branded, "another application (application_id 0x0f055111");

  // another application's id even on a file that has no tables
  const auto empty_branded = dir_ / "empty-branded.db";
  {
    SQLite::Database other(empty_branded.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    other.exec("PRAGMA application_id = 1");
  }
  expect_refused(empty_branded, "another application");
}

TEST_F(OpenTest, ANewerSchemaVersionIsRefused) {
  const auto file = dir_ / "future.db";
  { Writer writer(file); }
  {
    SQLite::Database raw(file.string(), SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA user_version = " + std::to_string(detail::schema_version() + 1));
  }
  expect_refused(file, "schema version " + std::to_string(detail::schema_version() + 1) + " is newer");
}

TEST_F(OpenTest, ANewerSchemaVersionStillInTheWalIsRefused) {
  // the header in the main file is stale until a checkpoint; the check must see the WAL
  const auto file = dir_ / "future-wal.db";
  { Writer writer(file); }
  SQLite::Database raw(file.string(), SQLite::OPEN_READWRITE);
  raw.exec("PRAGMA wal_autocheckpoint = 0");
  raw.exec("PRAGMA user_version = 99");
  const std::string main_file = file_bytes(file);
  EXPECT_NE(refusal([&] { Writer writer(file); }).find("schema version 99 is newer"), std::string::npos);
  EXPECT_NE(refusal([&] { Reader reader(file); }).find("schema version 99 is newer"), std::string::npos);
  EXPECT_TRUE(file_bytes(file) == main_file);
}

TEST_F(OpenTest, AReaderNeverCreatesADatabase) {
  const auto missing = dir_ / "missing.db";
  EXPECT_NE(refusal([&] { Reader reader(missing); }).find(missing.string() + ": no such database file"),
            std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(missing));
  EXPECT_TRUE(directory_listing(dir_.path()).empty());

  const auto empty = dir_ / "empty.db";
  write_bytes(empty, "");
  const std::string message = refusal([&] { Reader reader(empty); });
  EXPECT_NE(message.find(empty.string() + ": an empty file, not a teamtune database"), std::string::npos) << message;
  EXPECT_EQ(std::filesystem::file_size(empty), 0U);
  EXPECT_EQ(directory_listing(dir_.path()), std::vector<std::string>{"empty.db"});
}

TEST_F(OpenTest, ABlankSqliteFileIsInitialisedByTheWriterOnly) {
  const auto file = dir_ / "blank.db";
  { SQLite::Database blank(file.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE); blank.exec("VACUUM"); }
  EXPECT_NE(refusal([&] { Reader reader(file); }).find("not yet a teamtune database"), std::string::npos);
  { Writer writer(file); }
  EXPECT_TRUE(Reader(file).runs().empty());

  const auto zero = dir_ / "zero.db";
  write_bytes(zero, "");
  { Writer writer(zero); }
  EXPECT_TRUE(Reader(zero).runs().empty());
}

// A process killed in the middle of its first transaction leaves a hot journal, which a
// read-only connection cannot roll back: the reader says so, the writer rolls it back.
TEST_F(OpenTest, AWriteCutOffByADeadProcessIsRefusedByTheReaderAndRolledBackByTheWriter) {
  const auto file = dir_ / "cut.db";
  { SQLite::Database blank(file.string(), SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE); blank.exec("VACUUM"); }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // a cache of one page spills the transaction into the file, journal first
    SQLite::Database database(file.string(), SQLite::OPEN_READWRITE);
    database.exec("PRAGMA cache_size = 1; BEGIN; CREATE TABLE cut (x)");
    for (int i = 0; i < 500; ++i) database.exec("INSERT INTO cut VALUES (zeroblob(500))");
    ::_exit(0);  // dies without commit or rollback
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  ASSERT_TRUE(std::filesystem::exists(file.string() + "-journal"));
  const std::string before = file_bytes(file);
  const std::string message = refusal([&] { Reader reader(file); });
  EXPECT_NE(message.find("a write that was cut off"), std::string::npos) << message;
  EXPECT_EQ(file_bytes(file), before);
  { Writer writer(file); }
  EXPECT_TRUE(Reader(file).runs().empty());
}

TEST_F(OpenTest, AMissingDirectoryIsNamed) {
  const auto file = dir_ / "no" / "such" / "dir" / "t.db";
  const std::string message = refusal([&] { Writer writer(file); });
  EXPECT_NE(message.find("directory " + (dir_ / "no" / "such" / "dir").string() + " does not exist"),
            std::string::npos)
      << message;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "no"));
  EXPECT_NE(refusal([&] { Reader reader(file); }).find("no such database file"), std::string::npos);
}

TEST_F(OpenTest, ADirectoryIsNotADatabase) {
  std::filesystem::create_directory(dir_ / "folder.db");
  const std::string message = refusal([&] { Writer writer(dir_ / "folder.db"); });
  EXPECT_NE(message.find("folder.db: a directory, not a database file"), std::string::npos) << message;
}

// A FIFO would block the header read forever, /dev/null read as a blank database and fail
// with "disk I/O error"; both are refused by name.
TEST_F(OpenTest, AFileThatIsNotARegularFileIsRefused) {
  const auto fifo = dir_ / "pipe.db";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::filesystem::path& file : {fifo, std::filesystem::path("/dev/null")}) {
    EXPECT_EQ(refusal([&] { Writer writer(file); }), file.string() + ": not a regular file, so not a database file");
    EXPECT_EQ(refusal([&] { Reader reader(file); }), file.string() + ": not a regular file, so not a database file");
  }
}

// teamtune's application id with user_version 0 (tables or not): migrating would create
// them again ("table runs already exists", an internal error).
TEST_F(OpenTest, TeamtunesApplicationIdWithSchemaVersionZeroIsRefused) {
  const auto file = dir_ / "zero.db";
  { Writer writer(file); }
  {
    SQLite::Database raw(file.string(), SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA user_version = 0");
  }
  expect_refused(file, "teamtune's application_id but schema version 0: not a database teamtune wrote");
}

// A damaged page: the writer checks the whole file before it writes and leaves it as it
// was; a reader that meets the damage names the file (bad input, not an internal error).
TEST_F(OpenTest, ADamagedDatabaseIsRefusedByTheWriterAndNamedByTheReader) {
  const auto file = dir_ / "damaged.db";
  std::int64_t run_id = 0;
  {
    Writer writer(file);
    run_id = writer.create_or_find_run(sample::run("damaged", 2)).id;
    for (int number = 1; number <= 40; ++number) writer.record_trial(run_id, sample::trial(number, 2));
  }
  std::size_t page = 0;  // the root page of the matches table: every read of a trial's matches passes it
  std::size_t page_size = 0;
  {
    SQLite::Database raw(file.string(), SQLite::OPEN_READWRITE);
    raw.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    page = static_cast<std::size_t>(raw.execAndGet("SELECT rootpage FROM sqlite_schema WHERE name = 'matches'").getInt64());
    page_size = static_cast<std::size_t>(raw.execAndGet("PRAGMA page_size").getInt64());
  }
  std::string bytes = file_bytes(file);
  ASSERT_GE(bytes.size(), page * page_size);
  const std::size_t start = (page - 1) * page_size;
  for (std::size_t i = start + 8; i < start + 400; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
  write_bytes(file, bytes);
  const std::string writer_refusal = refusal([&] { Writer writer(file); });
  EXPECT_EQ(writer_refusal.rfind(file.string() + ": the database is damaged (PRAGMA integrity_check: ", 0), 0U)
      << writer_refusal;
  EXPECT_EQ(writer_refusal.find('\n'), std::string::npos) << writer_refusal;
  EXPECT_TRUE(file_bytes(file) == bytes);
  // every trial read back: the damage is met on the way (invalid_argument, not runtime_error)
  const std::string reader_refusal = refusal([&] {
    Reader reader(file);
    for (const TrialSummary& trial : reader.trials(run_id, TrialOrder::kNumber)) reader.trial(trial.id);
  });
  EXPECT_NE(reader_refusal.find(file.string() + ": the database is damaged ("), std::string::npos) << reader_refusal;
}

// Runs `body` in a child process as an unprivileged user (root may write anywhere) and
// returns what it wrote to the pipe.
template <typename Body>
std::string as_unprivileged_user(Body body) {
  int pipe_ends[2];
  if (::pipe(pipe_ends) != 0) return "pipe failed";
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(pipe_ends[0]);
    constexpr uid_t kNobody = 65534;
    if (::geteuid() == 0 && (::setgid(kNobody) != 0 || ::setuid(kNobody) != 0)) ::_exit(3);
    std::string text;
    try {
      text = body();
    } catch (const std::exception& error) {
      text = std::string("exception: ") + error.what();
    }
    const auto written = ::write(pipe_ends[1], text.data(), text.size());
    ::_exit(written == static_cast<ssize_t>(text.size()) ? 0 : 4);
  }
  ::close(pipe_ends[1]);
  std::string text;
  char buffer[512];
  for (ssize_t n; (n = ::read(pipe_ends[0], buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_ends[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  return text;
}

TEST_F(OpenTest, AReadOnlyDirectoryIsNamed) {
  const auto locked = dir_ / "locked";
  std::filesystem::create_directory(locked);
  ::chmod(locked.c_str(), 0555);
  const auto file = locked / "t.db";
  const std::string message = as_unprivileged_user([&] { return refusal([&] { Writer writer(file); }); });
  EXPECT_NE(message.find(file.string() + ": directory " + locked.string() + " is not writable"), std::string::npos)
      << message;
  EXPECT_TRUE(directory_listing(locked).empty());
}

TEST_F(OpenTest, AReadOnlyDatabaseFileIsNamedAndLeftAlone) {
  const auto shared = dir_ / "shared";
  std::filesystem::create_directory(shared);
  ::chmod(shared.c_str(), 0777);
  const auto file = shared / "sealed.db";
  {
    Writer writer(file);
    writer.create_or_find_run(sample::run("kept", 2));
  }
  ::chmod(file.c_str(), 0444);
  const std::string before = file_bytes(file);
  const std::string message = as_unprivileged_user([&] { return refusal([&] { Writer writer(file); }); });
  EXPECT_NE(message.find(file.string() + ": the database file is not writable"), std::string::npos) << message;
  EXPECT_TRUE(file_bytes(file) == before);
  // reading needs no write permission on the file
  EXPECT_EQ(as_unprivileged_user([&] { return Reader(file).runs().at(0).name; }), "kept");
  EXPECT_TRUE(file_bytes(file) == before);
}

TEST_F(OpenTest, AReaderReadsADatabaseInADirectoryItCannotWrite) {
  // someone else's results: SQLite cannot create FILE-shm there, the reader still works
  const auto file = dir_ / "archived.db";
  {
    Writer writer(file);
    const RunHandle run = writer.create_or_find_run(sample::run("archived", 2));
    writer.record_trial(run.id, sample::trial(1, 2));
  }
  const auto listing = directory_listing(dir_.path());
  EXPECT_EQ(as_unprivileged_user([&] {
              const Reader reader(file);
              return reader.runs().at(0).name + " " + std::to_string(reader.trials(1).size());
            }),
            "archived 1");
  EXPECT_EQ(directory_listing(dir_.path()), listing);
}

// A database given as a symbolic link is the file it leads to, for the reader and the
// writer alike (before: "cannot read: Too many levels of symbolic links"); a link to
// nothing, or a loop, is refused and nothing is created (before: the writer made the
// file the link named, then refused it).
TEST_F(OpenTest, ADatabaseLinkIsFollowedAndALinkToNothingIsRefused) {
  const auto file = dir_ / "real.db";
  {
    Writer writer(file);
    writer.create_or_find_run(sample::run("a", 2));
  }
  std::filesystem::create_directories(dir_ / "links");
  std::filesystem::create_symlink("../real.db", dir_ / "links" / "link.db");
  {
    Writer writer(dir_ / "links" / "link.db");
    writer.create_or_find_run(sample::run("b", 2));
  }
  EXPECT_TRUE(std::filesystem::is_symlink(dir_ / "links" / "link.db"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "links" / "link.db-wal"));
  EXPECT_EQ(Reader(dir_ / "links" / "link.db").runs().size(), 2U);

  std::filesystem::create_symlink("missing.db", dir_ / "dangling.db");
  std::filesystem::create_symlink("loop.db", dir_ / "loop.db");
  const auto listing = directory_listing(dir_.path());
  for (const bool writing : {true, false}) {
    const auto open = [&](const std::filesystem::path& path) {
      return writing ? refusal([&] { Writer writer(path); }) : refusal([&] { Reader reader(path); });
    };
    EXPECT_EQ(open(dir_ / "dangling.db"), (dir_ / "dangling.db").string() +
                                              ": a symbolic link to missing.db, which does not exist; not opened "
                                              "(give the database file itself)");
    EXPECT_EQ(open(dir_ / "loop.db"), (dir_ / "loop.db").string() + ": a symbolic link that loops; not opened");
  }
  EXPECT_EQ(directory_listing(dir_.path()), listing);
}

// SQLITE_FULL was an internal error (exit 3): it is base::Failure (exit 1) naming the
// file, and the transaction that met it is rolled back, so nothing committed is lost. A
// small tmpfs, as root.
TEST_F(OpenTest, AFullDiskIsAFailureNamingTheFileAndKeepsWhatWasCommitted) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const auto small = dir_ / "small";
  std::filesystem::create_directories(small);
  if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=200k") != 0) GTEST_SKIP() << "cannot mount a tmpfs here";
  struct Unmount {
    std::filesystem::path at;
    ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
  } unmount{small};
  const auto file = small / "t.db";
  int committed = 0;
  std::string failure;
  {
    Writer writer(file);
    const RunHandle run = writer.create_or_find_run(sample::run("a", 40));
    try {
      for (int number = 1; number <= 1000; ++number) {
        writer.record_trial(run.id, sample::trial(number, 40));
        committed = number;
      }
    } catch (const base::Failure& e) {
      failure = e.what();
    }
  }
  EXPECT_GT(committed, 0);
  EXPECT_EQ(failure.rfind(file.string() + ": the disk is full (recording ", 0), 0U) << failure;
  EXPECT_NE(failure.find("everything committed before is kept"), std::string::npos) << failure;
  const Reader reader(file);
  EXPECT_EQ(reader.runs().front().trial_count, committed);
}

}  // namespace
}  // namespace teamtune::db
