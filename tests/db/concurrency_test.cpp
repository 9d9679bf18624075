// Concurrency (issue 5 "Must show"): one reader process querying every 50 ms while the
// writer process commits 1 000 trials x 16 matches. No error may reach the reader, and it
// must never see a trial without all its matches.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "db/reader.h"
#include "db/writer.h"
#include "tests/db/process.h"
#include "tests/db/temp_dir.h"

namespace teamtune::db {
namespace {

using testing::Child;
using testing::TempDir;

TEST(ConcurrencyTest, AReaderEvery50MsSeesOnlyCompleteTrialsAndNoErrors) {
  constexpr int kTrials = 1000;
  constexpr int kMatches = 16;
  const TempDir dir;
  const auto file = dir / "concurrent.db";
  const auto stop = dir / "stop";
  // the database exists when the reader starts, as once a tuning run has begun
  { Writer create(file); }

  Child reader({TEAMTUNE_DB_HELPER, "read", file.string(), stop.string(), "50"});
  Child writer({TEAMTUNE_DB_HELPER, "write", file.string(), "concurrent", std::to_string(kTrials),
                std::to_string(kMatches)});
  const std::string written = writer.output();
  const int writer_status = writer.wait();
  ASSERT_TRUE(WIFEXITED(writer_status) && WEXITSTATUS(writer_status) == 0) << "writer status " << writer_status;
  EXPECT_NE(written.find("committed " + std::to_string(kTrials) + "\n"), std::string::npos);

  std::ofstream(stop) << "done\n";
  const std::string summary_text = reader.output();
  const int reader_status = reader.wait();
  EXPECT_TRUE(WIFEXITED(reader_status) && WEXITSTATUS(reader_status) == 0) << "reader status " << reader_status;
  const auto summary = nlohmann::json::parse(summary_text);
  std::cout << "reader: " << summary.dump() << '\n';
  EXPECT_EQ(summary["errors"], 0);
  EXPECT_EQ(summary["problems"], 0);
  EXPECT_EQ(summary["trials_verified"], kTrials);
  // it really ran alongside the writer
  EXPECT_GE(summary["queries"].get<int>(), 5);

  const CheckReport report = Reader(file).check();
  EXPECT_TRUE(report.ok());
}

}  // namespace
}  // namespace teamtune::db
