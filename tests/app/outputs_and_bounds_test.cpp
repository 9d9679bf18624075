// The real binary against what a hostile but realistic user tries (docs/RELIABILITY.md,
// cases 12-21): outputs at devices, FIFOs and links; outputs that are inputs; extreme
// learning options; huge counts; a database given as a link; a full disk; a trial
// without its weights. Each refusal is one line, exit 2 (1 for the full disk), and
// leaves every file as it was.
#include <SQLiteCpp/SQLiteCpp.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "tests/app/cli.h"
#include "tests/db/temp_dir.h"

namespace teamtune::app::testing {
namespace {

namespace fs = std::filesystem;
using db::testing::file_bytes;
using db::testing::TempDir;

class OutputsAndBoundsTest : public ::testing::Test {
 protected:
  // one small stored run for the tests that read a database: 3 trials of 2 matches
  static void SetUpTestSuite() {
    directory_ = new TempDir;
    const CommandOutput tune = teamtune("tune --db " + good_db() + " --run a --max-evals 3 --matches 2 "
                                        "--half-seconds 5 --opponents chaser --validation-matches 2 --workers 1 --quiet");
    ASSERT_EQ(tune.exit_code, 0) << tune.err;
    SQLite::Database(good_db(), SQLite::OPEN_READWRITE).exec("PRAGMA wal_checkpoint(TRUNCATE)");
  }
  static void TearDownTestSuite() {
    delete directory_;
    directory_ = nullptr;
  }
  static std::string good_db() { return (*directory_ / "good.db").string(); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // a copy of the stored run that a test may change
  std::string copy_of_good_db(const std::string& name) const {
    fs::copy_file(good_db(), path(name));
    return path(name);
  }
  static void expect_one_line(const CommandOutput& result, int exit_code, const std::vector<std::string>& words) {
    EXPECT_EQ(result.exit_code, exit_code) << result.err;
    EXPECT_EQ(result.err_lines(), 1) << result.err;
    EXPECT_EQ(result.err.rfind("teamtune: ", 0), 0U) << result.err;
    for (const std::string& word : words) EXPECT_NE(result.err.find(word), std::string::npos) << word << " in " << result.err;
  }

  TempDir dir_;
  static TempDir* directory_;
};

TempDir* OutputsAndBoundsTest::directory_ = nullptr;

// ---- 12: an output never replaces a device, a FIFO or a link ----

TEST_F(OutputsAndBoundsTest, AnOutputLinkIsWrittenThroughAndStaysALink) {
  { std::ofstream(path("target.json")) << "{}"; }
  fs::create_symlink("target.json", path("record.json"));
  const CommandOutput match = teamtune("match --half-seconds 2 --record " + path("record.json"));
  ASSERT_EQ(match.exit_code, 0) << match.err;
  EXPECT_TRUE(fs::is_symlink(path("record.json")));
  EXPECT_NE(file_bytes(path("target.json")).find("\"frames\""), std::string::npos);
  // the PNG of a learning curve goes by the same rule (cairo wrote it itself before)
  { std::ofstream(path("curve-target.png")) << "old"; }
  fs::create_symlink("curve-target.png", path("curve.png"));
  const CommandOutput learn =
      teamtune("learn approach --episodes 20 --curve-window 5 -o " + path("p.json") + " --curve " + path("curve.png"));
  ASSERT_EQ(learn.exit_code, 0) << learn.err;
  EXPECT_TRUE(fs::is_symlink(path("curve.png")));
  EXPECT_EQ(file_bytes(path("curve-target.png")).substr(1, 3), "PNG");
  // a link to nothing is refused, and nothing is created
  fs::create_symlink("nowhere.json", path("dangling.json"));
  expect_one_line(teamtune("best --db " + good_db() + " --run a -o " + path("dangling.json")), 2,
                  {path("dangling.json"), "a symbolic link to a file that does not exist"});
  EXPECT_FALSE(fs::exists(path("nowhere.json")));
}

TEST_F(OutputsAndBoundsTest, AFifoOutputIsWrittenToAndStaysAFifo) {
  ASSERT_EQ(::mkfifo(path("fifo").c_str(), 0600), 0);
  std::string read;
  std::thread reader([&] { read = file_bytes(path("fifo")); });
  const CommandOutput match = teamtune("match --half-seconds 2 --record " + path("fifo"));
  reader.join();
  ASSERT_EQ(match.exit_code, 0) << match.err;
  EXPECT_TRUE(fs::is_fifo(path("fifo")));
  EXPECT_NE(read.find("\"frames\""), std::string::npos);
}

// As root, `match --record /dev/null` made the system's /dev/null a regular file: the same
// on device nodes of our own (root only).
TEST_F(OutputsAndBoundsTest, ADeviceOutputIsWrittenToOrRefusedNeverReplaced) {
  if (::geteuid() != 0) GTEST_SKIP() << "making device nodes needs root";
  ASSERT_EQ(::mknod(path("null").c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
  ASSERT_EQ(::mknod(path("full").c_str(), S_IFCHR | 0666, makedev(1, 7)), 0);
  ASSERT_EQ(::mknod(path("disk").c_str(), S_IFBLK | 0600, makedev(7, 0)), 0);
  const CommandOutput null = teamtune("match --half-seconds 2 --record " + path("null"));
  EXPECT_EQ(null.exit_code, 0) << null.err;
  EXPECT_TRUE(fs::is_character_file(path("null")));
  // /dev/full: writing fails as on a full disk, exit 1
  expect_one_line(teamtune("best --db " + good_db() + " --run a -o " + path("full")), 1,
                  {path("full"), "writing failed (No space left on device)"});
  EXPECT_TRUE(fs::is_character_file(path("full")));
  expect_one_line(teamtune("match --half-seconds 2 --record " + path("disk")), 2,
                  {path("disk"), "a block device (a disk), which teamtune never writes"});
  EXPECT_TRUE(fs::is_block_file(path("disk")));
}

// ---- 13: every output against every input and against each other ----

TEST_F(OutputsAndBoundsTest, LearnOutputsAreComparedWithItsInputsAndWithEachOther) {
  const std::string db = path("y.db");
  ASSERT_EQ(teamtune("learn approach --episodes 5 -o " + path("first.json") + " --db " + db).exit_code, 0);
  SQLite::Database(db, SQLite::OPEN_READWRITE).exec("PRAGMA wal_checkpoint(TRUNCATE)");
  const std::string stored = file_bytes(db);
  expect_one_line(teamtune("learn approach --episodes 5 --db " + db + " -o " + db), 2, {"-o = '" + db + "'", "(given as --db)"});
  expect_one_line(teamtune("learn kick --episodes 5 --db " + db + " -o " + db + "-wal"), 2,
                  {"-o = '" + db + "-wal'", "(the write-ahead log of --db)"});
  expect_one_line(teamtune("learn kick --episodes 5 --db " + db + " -o " + path("k.json") + " --curve " + db), 2,
                  {"--curve = '" + db + "'", "(given as --db)"});
  expect_one_line(teamtune("learn evaluate --policy " + path("first.json") + " --db " + db + " --plot " + db), 2,
                  {"--plot = '" + db + "'"});
  EXPECT_EQ(file_bytes(db), stored);
  EXPECT_FALSE(fs::exists(path("k.json")));

  const std::string policy = file_bytes(path("first.json"));
  fs::create_hard_link(path("first.json"), path("hard.json"));
  expect_one_line(teamtune("learn evaluate --policy " + path("first.json") + " --plot " + path("hard.json")), 2,
                  {"--plot = '" + path("hard.json") + "'", "the same file as " + path("first.json") + " (given as --policy)"});
  { std::ofstream(path("c.json")) << R"({"task": {}})"; }
  expect_one_line(teamtune("learn approach --episodes 5 --config " + path("c.json") + " -o " + path("c.json")), 2,
                  {"(given as --config)"});
  expect_one_line(teamtune("learn approach --episodes 5 -o " + path("first.json") + " --curve " + path("first.json")), 2,
                  {"--curve = '" + path("first.json") + "'", "(given as -o)"});
  EXPECT_EQ(file_bytes(path("first.json")), policy);
  EXPECT_EQ(file_bytes(path("c.json")), R"({"task": {}})");
  expect_one_line(teamtune("match --half-seconds 2 --record " + path("r.json") + " --replay " + path("r.json")), 2,
                  {"--replay = '" + path("r.json") + "'", "(given as --record)"});
  EXPECT_FALSE(fs::exists(path("r.json")));
}

// ---- 14: learning options that overflowed into NaN (heap corruption, SIGABRT) ----

TEST_F(OutputsAndBoundsTest, ExtremeLearningOptionsAreRefusedByName) {
  expect_one_line(teamtune("learn approach --episodes 1 --noise 1e200 -o " + path("x.json")), 2,
                  {"--noise = 1e+200: must be at most 100"});
  const std::vector<std::pair<std::string, std::string>> configs{
      {R"({"task":{"noise":{"position_sigma":1e200}}})", "task.noise.position_sigma = 1e+200: must be at most 10"},
      {R"({"task":{"ball_speed_max":1e200}})", "task.ball_speed_max = 1e+200: must be at most 100"},
      {R"({"task":{"noise":{"velocity_sigma":1e300}}})", "task.noise.velocity_sigma = 1e+300: must be at most 100"},
      {R"({"learner":{"features":{"speed":1e-300}}})", "learner.features.speed = 1e-300: must be in [0.001, 1000]"}};
  for (const auto& [config, words] : configs) {
    { std::ofstream(path("c.json")) << config; }
    expect_one_line(teamtune("learn approach --episodes 1 --config " + path("c.json") + " -o " + path("x.json")), 2,
                    {path("c.json") + ": " + words});
  }
  EXPECT_FALSE(fs::exists(path("x.json")));
}

// ---- 15, 16: counts bounded, read as 64 bits, checked before anything is made ----

TEST_F(OutputsAndBoundsTest, HugeCountsAreRefusedBeforeAnythingIsCreated) {
  const std::string db = path("new.db");
  const std::vector<std::pair<std::string, std::string>> commands{
      {"tune --db " + db + " --run r --matches 2147483647", "--matches: 2147483647: must be at most 100000"},
      {"tune --db " + db + " --run r --matches 1000000000", "--matches: 1000000000: must be at most 100000"},
      {"tune --db " + db + " --run r --matches 18446744073709551617", "--matches: 18446744073709551617: must be at most"},
      {"tune --db " + db + " --run r --validation-matches 2147483647", "--validation-matches: 2147483647: must be at most"},
      {"sweep --db " + db + " --run r --weight ours_attack.shot_chance=0:1:3 --matches 2147483647", "--matches: 2147483647"},
      {"screen --db " + db + " --run r --matches 2147483647", "--matches: 2147483647"},
      {"validate --db " + good_db() + " --trial 1 --matches 100000000", "--matches: 100000000: must be at most"},
      {"learn approach --episodes 2000000000 -o " + path("p.json"), "--episodes: 2000000000: must be at most"},
      {"screen --db " + db + " --run r --trajectories 4294967298", "--trajectories: 4294967298: must be at most"},
      {"sweep --db " + db + " --run r --weight ours_attack.shot_chance=0:1:4294967299",
       "ours_attack.shot_chance=0:1:4294967299': N must be at most 1000 values"},
      {"sweep --db " + db + " --run r --weight ours_attack.shot_chance=0:1:2147483648",
       "ours_attack.shot_chance=0:1:2147483648': N must be at most 1000 values"}};
  for (const auto& [command, words] : commands) {
    expect_one_line(teamtune(command), 2, {words});
    EXPECT_FALSE(fs::exists(db)) << command;
  }
  // --help says the bound and why
  const CommandOutput help = teamtune("tune --help");
  EXPECT_NE(help.out.find("at most 100000"), std::string::npos) << help.out;
}

// ---- 17: a database given as a symbolic link ----

TEST_F(OutputsAndBoundsTest, ADatabaseLinkIsFollowedAndALinkToNothingCreatesNothing) {
  const std::string db = copy_of_good_db("real.db");
  fs::create_symlink("real.db", path("link.db"));
  for (const std::string& command : {"runs --db " + path("link.db"), "trials --db " + path("link.db") + " --run a",
                                     "report --db " + path("link.db") + " -o " + path("report.html")}) {
    const CommandOutput result = teamtune(command);
    EXPECT_EQ(result.exit_code, 0) << command << ": " << result.err;
  }
  const CommandOutput tune = teamtune("tune --db " + path("link.db") + " --run b --max-evals 1 --matches 2 --half-seconds 5 "
                                      "--opponents chaser --validation-matches 0 --workers 1 --quiet");
  EXPECT_EQ(tune.exit_code, 0) << tune.err;
  EXPECT_TRUE(fs::is_symlink(path("link.db")));
  EXPECT_NE(teamtune("runs --db " + db).out.find(" b "), std::string::npos);
  // the report's output is compared with the database's -wal beside the link's target
  expect_one_line(teamtune("report --db " + path("link.db") + " -o " + db + "-wal"), 2, {"(the write-ahead log of --db)"});

  fs::create_symlink("missing.db", path("dangling.db"));
  fs::create_symlink("loop.db", path("loop.db"));
  const std::string tune_into = " --run r --max-evals 1 --matches 2 --half-seconds 5 --workers 1 --quiet";
  expect_one_line(teamtune("tune --db " + path("dangling.db") + tune_into), 2,
                  {path("dangling.db") + ": a symbolic link to missing.db, which does not exist"});
  expect_one_line(teamtune("tune --db " + path("loop.db") + tune_into), 2, {path("loop.db") + ": a symbolic link that loops"});
  expect_one_line(teamtune("runs --db " + path("dangling.db")), 2, {"which does not exist"});
  EXPECT_FALSE(fs::exists(path("missing.db")));
  EXPECT_FALSE(fs::exists(path("missing.db-wal")));
}

// ---- 18: a full disk is a failure outside the code, and loses nothing ----

TEST_F(OutputsAndBoundsTest, AFullDiskIsExitOneNamingTheFileAndLosesNothing) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  const fs::path small = dir_.path() / "small";
  fs::create_directories(small);
  if (::mount("tmpfs", small.c_str(), "tmpfs", 0, "size=400k") != 0) GTEST_SKIP() << "cannot mount a tmpfs here";
  struct Unmount {
    fs::path at;
    ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
  } unmount{small};
  const std::string db = (small / "t.db").string();
  const CommandOutput tune = teamtune("tune --db " + db + " --run a --max-evals 200 --matches 2 --half-seconds 1 "
                                      "--opponents chaser --validation-matches 0 --workers 1 --quiet");
  expect_one_line(tune, 1, {db + ": the disk is full", "everything committed before is kept"});
  EXPECT_EQ(tune.err.find("internal error"), std::string::npos) << tune.err;
  // what was committed is there and whole, and the run goes on once there is space
  fs::copy_file(db, path("copy.db"));
  if (fs::exists(db + "-wal")) fs::copy_file(db + "-wal", path("copy.db-wal"));
  SQLite::Database copy(path("copy.db"), SQLite::OPEN_READWRITE);
  EXPECT_EQ(copy.execAndGet("PRAGMA integrity_check").getString(), "ok");
  EXPECT_GT(copy.execAndGet("SELECT count(*) FROM trials").getInt(), 0);
}

// ---- 19: a trial without its weights ----

TEST_F(OutputsAndBoundsTest, ATrialWithoutItsWeightsIsNamedByEveryReader) {
  const std::string db = copy_of_good_db("gap.db");
  SQLite::Database(db, SQLite::OPEN_READWRITE).exec("DELETE FROM trial_params WHERE trial_id = 2");
  const std::string stored = file_bytes(db);
  expect_one_line(teamtune("report --db " + db + " -o " + path("r.html")), 2, {db + ": trial 2: weight ", " is not stored"});
  expect_one_line(teamtune("reproduce --db " + db + " --trial 2"), 2, {"trial 2: weight ", " is not stored"});
  expect_one_line(teamtune("trials --db " + db + " --trial 2"), 2, {db + ": trial 2: weight ", " is not stored"});
  EXPECT_EQ(file_bytes(db), stored);
  EXPECT_FALSE(fs::exists(path("r.html")));
}

// ---- 21: the smaller ones ----

TEST_F(OutputsAndBoundsTest, CountErrorsNameTheFlagGivenAndComeBeforeTheFirstTrial) {
  expect_one_line(teamtune("screen --db " + path("s.db") + " --run s --trajectories 0"), 2, {"--trajectories"});
  EXPECT_EQ(teamtune("screen --db " + path("s.db") + " --run s --trajectories 0").err.find("--max-evals"), std::string::npos);
  const std::string db = path("v.db");
  const CommandOutput tune = teamtune("tune --db " + db + " --run v --max-evals 2 --matches 2 --half-seconds 5 "
                                      "--validation-matches 100001 --workers 1 --quiet");
  expect_one_line(tune, 2, {"--validation-matches: 100001"});
  EXPECT_FALSE(fs::exists(db));
}

}  // namespace
}  // namespace teamtune::app::testing
