// Input files named in errors; output files replaced atomically.
#include "base/files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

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

}  // namespace
}  // namespace teamtune::base
