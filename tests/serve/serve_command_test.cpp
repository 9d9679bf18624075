// teamtune serve as a user starts it: the real binary, its line naming the address, a
// warning off loopback, and bad input in one line with exit 2.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

#include "tests/app/cli.h"
#include "tests/reports/fixture_database.h"

// last: it brings <resolv.h>, whose _res macro would rename a parameter of Eigen's
#include <httplib.h>

namespace teamtune::serve {
namespace {

namespace fs = std::filesystem;
using app::testing::teamtune;

// `teamtune serve ARGUMENTS` in the background, until stop(); the first line of its
// standard output is read at start (the address it serves on).
class ServeProcess {
 public:
  explicit ServeProcess(const std::string& arguments) {
    const std::string base = ::testing::TempDir() + "/serve_process_" + std::to_string(::getpid());
    err_path_ = base + ".err";
    int out[2];
    EXPECT_EQ(::pipe(out), 0);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(out[1], 1);
      ::close(out[0]);
      ::close(out[1]);
      ::execl("/bin/sh", "sh", "-c", ("exec " + std::string(TEAMTUNE_BINARY) + " serve " + arguments + " 2> " + err_path_).c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(out[1]);
    FILE* stream = ::fdopen(out[0], "r");
    char line[4096] = {};
    if (std::fgets(line, sizeof line, stream) != nullptr) first_line_ = line;
    out_ = stream;
  }
  ~ServeProcess() { stop(); }

  const std::string& first_line() const { return first_line_; }
  std::string err() const { return app::testing::read_file(err_path_); }
  int port() const {
    std::smatch match;
    if (!std::regex_search(first_line_, match, std::regex(R"(http://[^/]+:(\d+)/)"))) return -1;
    return std::stoi(match[1].str());
  }
  // SIGINT, as Ctrl-C: returns how it ended (the exit status, or 128 + the signal)
  int stop() {
    if (pid_ <= 0) return status_;
    ::kill(pid_, SIGINT);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    if (out_ != nullptr) std::fclose(out_);
    out_ = nullptr;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return status_;
  }

 private:
  pid_t pid_ = -1;
  FILE* out_ = nullptr;
  std::string first_line_;
  std::string err_path_;
  int status_ = -1;
};

class ServeCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    directory_ = fs::path(::testing::TempDir()) / ("serve_command_test_" + std::to_string(::getpid()));
    fs::remove_all(directory_);
    fs::create_directories(directory_);
    db_ = (directory_ / "fixture.db").string();
    reports::testing::FixtureOptions fixture;
    fixture.trials = 12;
    fixture.second_trials = 0;
    reports::testing::write_fixture_database(db_, fixture);
  }
  void TearDown() override { fs::remove_all(directory_); }

  fs::path directory_;
  std::string db_;
};

TEST_F(ServeCommandTest, NamesTheAddressItServesAndAnswersThere) {
  ServeProcess serve("--db " + db_ + " --port 0");
  EXPECT_NE(serve.first_line().find("serving " + db_ + " read-only on http://127.0.0.1:"), std::string::npos)
      << serve.first_line();
  ASSERT_GT(serve.port(), 0) << serve.first_line();
  httplib::Client client("127.0.0.1", serve.port());
  const httplib::Result runs = client.Get("/api/runs");
  ASSERT_TRUE(runs);
  EXPECT_EQ(runs->status, 200);
  EXPECT_NE(runs->body.find("\"overnight\""), std::string::npos);
  EXPECT_EQ(serve.err(), "");  // loopback: no warning
  serve.stop();
}

TEST_F(ServeCommandTest, WarnsWhenListeningBeyondLoopback) {
  ServeProcess serve("--db " + db_ + " --host 0.0.0.0 --port 0");
  ASSERT_GT(serve.port(), 0) << serve.first_line();
  const std::string err = serve.err();
  EXPECT_NE(err.find("warning: listening on 0.0.0.0, not loopback"), std::string::npos) << err;
  serve.stop();
}

TEST_F(ServeCommandTest, APortInUseIsOneLine) {
  ServeProcess first("--db " + db_ + " --port 0");
  ASSERT_GT(first.port(), 0);
  const auto second = teamtune("serve --db " + db_ + " --port " + std::to_string(first.port()));
  EXPECT_EQ(second.exit_code, 2);
  EXPECT_EQ(second.err_lines(), 1) << second.err;
  EXPECT_NE(second.err.find("cannot listen on 127.0.0.1:" + std::to_string(first.port())), std::string::npos)
      << second.err;
  first.stop();
}

TEST_F(ServeCommandTest, BadInputIsOneLineAndExit2) {
  const struct {
    std::string arguments;
    std::string says;
  } cases[] = {
      {"--db " + (directory_ / "missing.db").string(), "missing.db"},
      {"--db " + directory_.string(), directory_.string()},
      {"--db " + db_ + " --port 70000", "--port"},
      {"--db " + db_ + " --port -1", "--port"},
      {"--db " + db_ + " --threads 0", "--threads"},
      {"--db " + db_ + " --host 192.0.2.1 --port 0", "cannot listen on 192.0.2.1:0"},
      {"--db " + db_ + " --host not..a..host --port 0", "cannot listen"},
      {"", "--db"},
  };
  for (const auto& c : cases) {
    const auto result = teamtune("serve " + c.arguments);
    EXPECT_EQ(result.exit_code, 2) << c.arguments << ": " << result.err;
    EXPECT_EQ(result.err_lines(), 1) << c.arguments << ": " << result.err;
    EXPECT_NE(result.err.find(c.says), std::string::npos) << c.arguments << ": " << result.err;
    EXPECT_EQ(result.out, "") << c.arguments;
  }
  // a file that is not a trial database is left as it was
  const fs::path text = directory_ / "notes.txt";
  { std::ofstream(text) << "not a database\n"; }
  const auto result = teamtune("serve --db " + text.string());
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(app::testing::read_file(text.string()), "not a database\n");
}

}  // namespace
}  // namespace teamtune::serve
