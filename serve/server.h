// teamtune serve: a read-only HTTP server of one trial database (docs/SERVE.md). Pages
// (the runs, a run's report that follows the run live, a trial, any stored match played
// again in the replay viewer) and the JSON behind them; it opens the database read-only
// for every request and never writes it.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "reports/report.h"
#include "serve/replays.h"

namespace teamtune::serve {

// The most --threads: requests worked on at once.
inline constexpr int kMaxThreads = 256;

struct ServeOptions {
  std::filesystem::path db;
  std::string host = "127.0.0.1";
  int port = 8080;                 // 0: a free port, which bind() returns
  int threads = 8;                 // requests answered at once (1 to kMaxThreads); more wait in the queue
  // A request must arrive whole within this long of its connection being taken up, or the
  // connection is closed: a client sending its headers a byte at a time holds a thread no
  // longer (docs/SERVE.md, "Safety"). Each read also waits at most 5 s.
  double request_seconds = 5;
  reports::ReportOptions report;   // a run page's settings (catalogue order, default weights)
  ReplayOptions replays;           // stored matches played again for the replay viewer
};

// The addresses only this machine reaches: 127.0.0.0/8, ::1 and localhost.
bool is_loopback(const std::string& host);

class Server {
 public:
  // @throws std::invalid_argument naming the file when the database cannot be opened
  // (missing, not SQLite, not teamtune's).
  explicit Server(ServeOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds the address; returns the port (the free one chosen for port 0).
  // @throws std::invalid_argument naming the address when it cannot be bound.
  int bind();
  // Answers requests until stop(); bind() first.
  void run();
  // From another thread: run() returns once the requests in progress are answered.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teamtune::serve
