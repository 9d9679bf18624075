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
