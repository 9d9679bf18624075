// Input files named in errors; output files replaced atomically.
#include "base/files.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <thread>
#include <fstream>
#include <nlohmann/json.hpp>

#include "base/field_error.h"

namespace teamtune::base {
namespace {

class FilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("teamtune-files-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path file(const std::string& name, const std::string& text) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  static std::string error_of(const std::filesystem::path& path) {
    try {
      read_json_file(path, "the test file");
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no error)";
  }
  static std::string error_of_bounded(const std::filesystem::path& path, std::uintmax_t max_bytes) {
    try {
      read_json_file(path, "the test file", max_bytes);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no error)";
  }
  std::filesystem::path dir_;
};

TEST_F(FilesTest, SyntaxErrorsNameTheFileTheByteAndTheKey) {
  const auto path = file("bad.json", R"({"weights": {"ours_attack": {"possession": NaN}}})");
  const std::string message = error_of(path);
  EXPECT_EQ(message.rfind(path.string() + ": weights.ours_attack.possession: not valid JSON (byte ", 0), 0U) << message;
  EXPECT_NE(message.find("JSON has no NaN or Infinity"), std::string::npos) << message;
}

TEST_F(FilesTest, ATruncatedFileIsNotToldAboutNaN) {
  const std::string message = error_of(file("cut.json", R"({"a": 1, "b": )"));
  EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
  EXPECT_EQ(message.find("JSON has no NaN"), std::string::npos) << message;
}

TEST_F(FilesTest, TruncatedAndEmptyTextSaySoAndOnlyANaNWordGetsTheNaNHint) {
  EXPECT_EQ(error_of(file("cut.json", R"({"weights": {"info)")),
            (dir_ / "cut.json").string() + ": weights: not valid JSON (byte 19: the text ends before the document does)");
  EXPECT_EQ(error_of(file("empty.json", "")), (dir_ / "empty.json").string() + ": not valid JSON (byte 1: there is no text)");
  EXPECT_EQ(error_of(file("word.json", R"({"a": infant})")).find("JSON has no NaN"), std::string::npos);
  EXPECT_NE(error_of(file("inf.json", R"({"a": -Infinity})")).find("JSON has no NaN or Infinity"), std::string::npos);
}

// The library stops at a NUL byte and keeps the last of two equal keys; both are refused.
TEST_F(FilesTest, ANulByteAndAKeyGivenTwiceAreRefused) {
  std::ofstream(dir_ / "nul.json", std::ios::binary) << std::string("{\"a\": {\"b\": 1}}\0junk", 17);
  EXPECT_EQ(error_of(dir_ / "nul.json"), (dir_ / "nul.json").string() + ": not valid JSON (byte 16: a NUL byte)");
  EXPECT_EQ(error_of(file("twice.json", R"({"a": {"b": 1, "b": 2}})")),
            (dir_ / "twice.json").string() + ": a.b: the key is given twice in one object");
  EXPECT_EQ(error_of(file("apart.json", R"({"a": {"b": 1}, "c": {"b": 2}})")), "(no error)");
}

// The parser throws out_of_range, not parse_error, for a number beyond a double: it was an
// internal error (found by the match_config fuzz target).
TEST_F(FilesTest, ANumberBeyondADoubleIsRefused) {
  EXPECT_EQ(error_of(file("huge.json", R"({"ball": {"mass": 1e999}})")),
            (dir_ / "huge.json").string() + ": the number 1e999 is beyond the range of a double (about 1.8e308)");
}

// 100 000 levels overflowed the stack (a segmentation fault); the limit is 100.
TEST_F(FilesTest, NestingDeeperThanAHundredLevelsIsRefused) {
  EXPECT_EQ(error_of(file("deep.json", std::string(100000, '[') + std::string(100000, ']'))),
            (dir_ / "deep.json").string() + ": nested deeper than 100 levels");
  EXPECT_EQ(error_of(file("objects.json", "{\"a\": " + std::string(150, '[') + std::string(150, ']') + "}")),
            (dir_ / "objects.json").string() + ": a: nested deeper than 100 levels");
  EXPECT_EQ(error_of(file("hundred.json", std::string(100, '[') + std::string(100, ']'))), "(no error)");
}

TEST_F(FilesTest, MissingFilesAndDirectoriesAreNamed) {
  EXPECT_EQ(error_of(dir_ / "none.json"), (dir_ / "none.json").string() + ": cannot open the test file");
  EXPECT_EQ(error_of(dir_), dir_.string() + ": cannot read the test file from it: it is a directory");
}

TEST_F(FilesTest, AtomicWriteReplacesTheFileAndLeavesNoTemporary) {
  const auto path = file("out.txt", "old");
  write_file_atomically(path, "new text");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "new text");
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
}

TEST_F(FilesTest, AFailedWriteLeavesTheOldFile) {
  const auto path = file("kept.txt", "old");
  std::filesystem::create_directories(path.string() + ".tmp");  // the temporary cannot be created
  EXPECT_THROW(write_file_atomically(path, "new"), std::invalid_argument);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "old");
}

// A policy of 1 M nodes was read whole (1.2 GB) before its node count was refused: a
// reader's bound on the size refuses such a file before reading it.
TEST_F(FilesTest, AFileLargerThanItsReadersBoundIsRefusedBeforeItIsRead) {
  const auto big = file("big.json", "[" + std::string(2000, ' ') + "]");
  EXPECT_EQ(error_of_bounded(big, 1000), big.string() +
                                             ": 2002 bytes, more than the test file can be (at most 1000 bytes); "
                                             "not read");
  EXPECT_EQ(error_of_bounded(big, 2002), "(no error)");
  // and an array of many objects parses as it is (the guard's own pass, then the document)
  std::string objects = "[";
  for (int i = 0; i < 50000; ++i) objects += std::string(i > 0 ? "," : "") + "{\"a\": " + std::to_string(i) + "}";
  const nlohmann::json parsed = parse_json_text(objects + "]", "objects");
  ASSERT_EQ(parsed.size(), 50000U);
  EXPECT_EQ(parsed[49999]["a"], 49999);
}

std::string text_of(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string message_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

// The one rule of every output: a link is written through to its target, which stays
// where it is (before: the link was replaced by a file and its target left as it was).
TEST_F(FilesTest, AnOutputThatIsASymbolicLinkIsWrittenThroughToItsTarget) {
  const auto target = file("target.json", "old");
  std::filesystem::create_directories(dir_ / "links");
  std::filesystem::create_symlink("../target.json", dir_ / "links" / "out.json");
  write_file_atomically(dir_ / "links" / "out.json", "new");
  EXPECT_TRUE(std::filesystem::is_symlink(dir_ / "links" / "out.json"));
  EXPECT_EQ(text_of(target), "new");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "links" / "out.json.tmp"));
  EXPECT_FALSE(std::filesystem::exists(target.string() + ".tmp"));
  // a link to nothing or to itself is refused, and nothing is created
  std::filesystem::create_symlink("missing.json", dir_ / "dangling.json");
  std::filesystem::create_symlink("loop.json", dir_ / "loop.json");
  EXPECT_EQ(message_of([&] { write_file_atomically(dir_ / "dangling.json", "x"); }),
            (dir_ / "dangling.json").string() +
                ": cannot write the output there: a symbolic link to a file that does not exist (missing.json); "
                "give the file itself");
  EXPECT_EQ(message_of([&] { check_writable(dir_ / "loop.json", "policy file"); }),
            (dir_ / "loop.json").string() + ": cannot write the output there: a symbolic link that loops");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "missing.json"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "dangling.json.tmp"));
}

// A FIFO is written to (its reader gets the text), never replaced by a file.
TEST_F(FilesTest, AnOutputThatIsAFifoIsWrittenToAndStaysAFifo) {
  const auto fifo = dir_ / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string read;
  std::thread reader([&] { read = text_of(fifo); });
  check_writable(fifo, "record");
  write_file_atomically(fifo, "through the pipe");
  reader.join();
  EXPECT_EQ(read, "through the pipe");
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
  EXPECT_FALSE(std::filesystem::exists(fifo.string() + ".tmp"));
  // /dev/stdout into a pipe: a link to a pipe, which has no path of its own
  int pipe_ends[2];
  ASSERT_EQ(::pipe(pipe_ends), 0);
  write_file_atomically("/proc/self/fd/" + std::to_string(pipe_ends[1]), "piped");
  ::close(pipe_ends[1]);
  char piped[16] = {};
  EXPECT_EQ(::read(pipe_ends[0], piped, sizeof piped), 5);
  EXPECT_STREQ(piped, "piped");
  ::close(pipe_ends[0]);
}

// As root, `match --record /dev/null` made the system's /dev/null a regular file. Devices
// of our own (root only): a character device is written to, a block device refused.
TEST_F(FilesTest, ACharacterDeviceIsWrittenToAndABlockDeviceIsRefused) {
  if (::geteuid() != 0) GTEST_SKIP() << "making device nodes needs root";
  const auto null = dir_ / "null";
  const auto full = dir_ / "full";
  const auto disk = dir_ / "loop";
  ASSERT_EQ(::mknod(null.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);
  ASSERT_EQ(::mknod(full.c_str(), S_IFCHR | 0666, makedev(1, 7)), 0);
  ASSERT_EQ(::mknod(disk.c_str(), S_IFBLK | 0600, makedev(7, 0)), 0);
  write_file_atomically(null, "discarded");
  EXPECT_TRUE(std::filesystem::is_character_file(null));
  // /dev/full: every write fails with ENOSPC, a failure outside the code (exit 1)
  EXPECT_THROW(write_file_atomically(full, std::string(100000, 'x')), Failure);
  EXPECT_TRUE(std::filesystem::is_character_file(full));
  EXPECT_EQ(message_of([&] { write_file_atomically(disk, "x"); }),
            disk.string() + ": cannot write the output there: a block device (a disk), which teamtune never writes");
  EXPECT_TRUE(std::filesystem::is_block_file(disk));
  EXPECT_FALSE(std::filesystem::exists(null.string() + ".tmp"));
}

// One check for every command: outputs against inputs and against each other, by
// identity (hard links too), a database with its -wal and -shm, beside a link's target.
TEST_F(FilesTest, OutputsAreComparedWithInputsAndWithEachOther) {
  const auto policy = file("p.json", "{}");
  const auto db = file("t.db", "");
  std::filesystem::create_hard_link(policy, dir_ / "hard.json");
  std::filesystem::create_symlink("t.db", dir_ / "link.db");
  const std::vector<InputFile> inputs = [&] {
    std::vector<InputFile> all = database_inputs(dir_ / "link.db", "--db");
    all.push_back({policy, "given as --policy"});
    return all;
  }();
  EXPECT_EQ(message_of([&] { check_command_files({{dir_ / "hard.json", "--plot"}}, inputs); }),
            "--plot = '" + (dir_ / "hard.json").string() + "': the same file as " + policy.string() +
                " (given as --policy): writing it would replace that file; choose another output file");
  EXPECT_NE(message_of([&] { check_command_files({{dir_ / "t.db-wal", "-o"}}, inputs); })
                .find("(the write-ahead log of --db)"),
            std::string::npos);
  EXPECT_NE(message_of([&] { check_command_files({{db, "--curve"}}, inputs); }).find("(given as --db)"),
            std::string::npos);
  // two outputs: the second one named, the first as what it is, also when neither exists yet
  EXPECT_EQ(message_of([&] { check_command_files({{dir_ / "new.json", "-o"}, {dir_ / "." / "new.json", "--curve"}}, {}); }),
            "--curve = '" + (dir_ / "." / "new.json").string() + "': the same file as " + (dir_ / "new.json").string() +
                " (given as -o): writing it would replace that file; choose another output file");
  EXPECT_EQ(message_of([&] { check_command_files({{dir_ / "a.json", "-o"}, {dir_ / "b.png", "--curve"}, {"", "--plot"}}, inputs); }),
            "(no error)");
  // character devices hold nothing to lose: /dev/null twice is fine
  EXPECT_EQ(message_of([&] { check_command_files({{"/dev/null", "--record"}, {"/dev/null", "--replay"}}, {}); }),
            "(no error)");
}

}  // namespace
}  // namespace teamtune::base
