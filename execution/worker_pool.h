// The local MatchExecutor: N worker processes (`teamtune worker`, worker.h), each on one
// Unix socket pair (its stdin and stdout), one match at a time each
// (docs/DETERMINISM.md).
//
// Matches go to the first free worker; results are put back in task order. A worker
// that dies (EOF on its socket), reports an error or does not answer within the match
// timeout (then it is killed) is replaced by a fresh one, which retries the match; a
// second failure of the same match fails it, and the rest of the batch is not started.
#pragma once

#include <sys/types.h>

#include <functional>
#include <string>
#include <vector>

#include "execution/match_executor.h"

namespace teamtune::execution {

struct WorkerPoolOptions {
  // The worker program and its arguments (e.g. {"/proc/self/exe", "worker"}); the pool
  // appends "--parent <coordinator pid>".
  std::vector<std::string> command;
  int workers = 2;
  double match_timeout_seconds = 300;  // s a worker may take for one match
  double start_timeout_seconds = 60;   // s a new worker may take to say it is ready
  // Readable when a signal arrived (signals.h); the pool then asks `abort_now` and,
  // when it says so, kills the workers and throws Aborted. -1: never.
  int cancel_fd = -1;
  std::function<bool()> abort_now;
};

class WorkerPool final : public MatchExecutor {
 public:
  // Starts the first worker and waits until it is ready; the others start when a batch
  // first has work for them, a replacement when its slot's next match is sent.
  // @throws std::runtime_error when a worker cannot be started.
  explicit WorkerPool(WorkerPoolOptions options);
  ~WorkerPool() override;
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  std::vector<MatchOutcome> play(const simcore::MatchConfig& config, std::span<const MatchTask> tasks) override;
  int parallelism() const override { return static_cast<int>(workers_.size()); }

  // The workers' process ids, by slot (-1: none); for tests and diagnostics.
  std::vector<pid_t> pids() const;
  // Workers started so far, replacements included.
  int started() const { return started_; }

 private:
  struct Worker {
    pid_t pid = -1;
    int fd = -1;
    std::string buffer;  // bytes read after the last complete line
  };

  // One call of play(): its tasks' dispatch over the workers and the requests in flight.
  class Batch;

  void start(std::size_t slot);
  // Kills (when `kill`) and reaps the worker; returns how it ended, e.g. "was killed by
  // signal 9 (Killed)".
  std::string stop(std::size_t slot, bool kill);
  // Kills and reaps every worker: at the end, and when a signal aborts a batch.
  void stop_all();
  bool read_line(std::size_t slot, std::string& line, double timeout_seconds);

  WorkerPoolOptions options_;
  std::vector<Worker> workers_;
  long next_id_ = 1;
  int started_ = 0;
};

}  // namespace teamtune::execution
