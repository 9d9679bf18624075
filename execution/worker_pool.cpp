#include "execution/worker_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "base/field_error.h"
#include "base/text.h"
#include "execution/dispatch.h"
#include "execution/worker.h"

extern char** environ;

namespace teamtune::execution {
namespace {

using Clock = std::chrono::steady_clock;

std::string system_error(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

std::string describe_status(int status) {
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    return "was killed by signal " + std::to_string(signal) + " (" + ::strsignal(signal) + ")";
  }
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  return "ended (wait status " + std::to_string(status) + ")";
}

void send_all(int fd, const std::string& text) {
  std::size_t sent = 0;
  while (sent < text.size()) {
    const ssize_t n = ::send(fd, text.data() + sent, text.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error(system_error("send"));
    sent += static_cast<std::size_t>(n);
  }
}

int milliseconds_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left + 1, 0, 60'000));
}

}  // namespace

WorkerPool::WorkerPool(WorkerPoolOptions options) : options_(std::move(options)) {
  if (options_.workers < 1) throw base::field_error("", "--workers", std::to_string(options_.workers), "must be >= 1");
  if (options_.command.empty()) throw std::invalid_argument("worker pool: no worker command");
  workers_.resize(static_cast<std::size_t>(options_.workers));
  // one worker at once, so that a worker that cannot start is known before any work;
  // the others when a batch needs them (--workers 1000 with 4-match trials starts 4)
  start(0);
}

WorkerPool::~WorkerPool() { stop_all(); }

std::vector<pid_t> WorkerPool::pids() const {
  std::vector<pid_t> pids;
  for (const Worker& worker : workers_) pids.push_back(worker.pid);
  return pids;
}

void WorkerPool::start(std::size_t slot) {
  int ends[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) != 0) throw std::runtime_error(system_error("socketpair"));
  // the child's end must not be 0 or 1 itself, or dup2 would keep its close-on-exec flag
  const int child_end = ::fcntl(ends[1], F_DUPFD_CLOEXEC, 3);
  ::close(ends[1]);
  std::vector<std::string> arguments = options_.command;
  arguments.push_back("--parent");
  arguments.push_back(std::to_string(::getpid()));
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, child_end, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, child_end, STDOUT_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  // an own process group: Ctrl-C on the terminal reaches the coordinator only
  posix_spawnattr_setpgroup(&attributes, 0);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attributes, &none);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigaddset(&defaults, SIGPIPE);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  const int error = ::posix_spawn(&pid, argv[0], &actions, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  ::close(child_end);
  if (error != 0) {
    ::close(ends[0]);
    throw std::runtime_error("cannot start the worker " + options_.command[0] + ": " + std::strerror(error));
  }
  Worker& worker = workers_[slot];
  worker = Worker{pid, ends[0], ""};
  ++started_;
  std::string hello;
  bool ready = false;
  if (read_line(slot, hello, options_.start_timeout_seconds)) {
    try {
      ready = nlohmann::json::parse(hello).value("ready", false);
    } catch (const nlohmann::json::exception&) {
      ready = false;
    }
  }
  if (!ready) {
    const std::string how = stop(slot, true);
    throw std::runtime_error("the worker " + options_.command[0] + " did not start (it " + how + ")");
  }
}

bool WorkerPool::read_line(std::size_t slot, std::string& line, double timeout_seconds) {
  Worker& worker = workers_[slot];
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_seconds));
  for (;;) {
    const std::size_t end = worker.buffer.find('\n');
    if (end != std::string::npos) {
      line = worker.buffer.substr(0, end);
      worker.buffer.erase(0, end + 1);
      return true;
    }
    if (Clock::now() >= deadline) return false;
    pollfd entry{worker.fd, POLLIN, 0};
    const int n = ::poll(&entry, 1, milliseconds_until(deadline));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) continue;
    char chunk[65536];
    const ssize_t got = ::read(worker.fd, chunk, sizeof chunk);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    worker.buffer.append(chunk, static_cast<std::size_t>(got));
  }
}

std::string WorkerPool::stop(std::size_t slot, bool kill) {
  Worker& worker = workers_[slot];
  std::string how = "ended";
  if (worker.pid > 0) {
    int status = 0;
    pid_t done = 0;
    if (!kill) {
      // it closed its socket; give it a moment to finish exiting
      for (int i = 0; i < 200 && (done = ::waitpid(worker.pid, &status, WNOHANG)) == 0; ++i) ::usleep(5000);
    }
    if (done == 0 || kill) {
      if (done == 0) ::kill(worker.pid, SIGKILL);
      while ((done = ::waitpid(worker.pid, &status, 0)) < 0 && errno == EINTR) {
      }
    }
    if (done == worker.pid) how = describe_status(status);
  }
  if (worker.fd >= 0) ::close(worker.fd);
  worker = Worker{};
  return how;
}

void WorkerPool::stop_all() {
  for (std::size_t slot = 0; slot < workers_.size(); ++slot) {
    if (workers_[slot].pid > 0) stop(slot, true);
  }
}

// The socket side of a batch; which task goes where, and what a failure means for the
// batch, is the Dispatch's. A failure replaces the worker in fail(); the retry is sent by
// the caller, so that sending (which can fail) and failing never call each other.
class WorkerPool::Batch {
 public:
  Batch(WorkerPool& pool, const simcore::MatchConfig& config, std::span<const MatchTask> tasks)
      : pool_(pool),
        request_writer_(config),
        tasks_(tasks),
        timeout_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(pool.options_.match_timeout_seconds))),
        dispatch_(tasks, pool.workers_.size()),
        requests_(pool.workers_.size()) {}

  std::vector<MatchOutcome> run();

 private:
  struct Request {
    long id = 0;
    Clock::time_point deadline;
  };

  void assign_idle();
  void send(std::size_t slot, std::size_t task);
  std::optional<std::size_t> fail(std::size_t slot, const std::string& reason, pid_t pid = 0);
  void fail_and_retry(std::size_t slot, const std::string& reason, pid_t pid = 0);
  void wait();
  void on_signal();
  void receive(std::size_t slot);
  void answer(std::size_t slot, const std::string& line);
  void check_deadlines();

  WorkerPool& pool_;
  RequestWriter request_writer_;
  std::span<const MatchTask> tasks_;
  const Clock::duration timeout_;
  Dispatch dispatch_;
  std::vector<Request> requests_;  // by slot; meaningful while dispatch_.busy(slot)
};

std::vector<MatchOutcome> WorkerPool::Batch::run() {
  for (;;) {
    assign_idle();
    if (!dispatch_.any_busy()) break;
    wait();
    check_deadlines();
  }
  return dispatch_.take_outcomes();
}

void WorkerPool::Batch::assign_idle() {
  for (std::size_t slot = 0; slot < pool_.workers_.size(); ++slot) {
    if (dispatch_.busy(slot)) continue;
    if (const std::optional<std::size_t> task = dispatch_.next_task()) send(slot, *task);
  }
}

// A worker that died while idle is only noticed here, when the request cannot be sent:
// that attempt fails too, and the retry goes to the worker's replacement.
void WorkerPool::Batch::send(std::size_t slot, std::size_t task) {
  for (std::optional<std::size_t> next = task; next;) {
    if (pool_.workers_[slot].pid <= 0) pool_.start(slot);
    dispatch_.assign(slot, *next);
    requests_[slot] = {pool_.next_id_++, Clock::now() + timeout_};
    try {
      send_all(pool_.workers_[slot].fd, request_writer_.line(requests_[slot].id, tasks_[*next]));
      return;
    } catch (const std::runtime_error& e) {
      const pid_t pid = pool_.workers_[slot].pid;
      const std::string how = pool_.stop(slot, false);
      next = fail(slot, how + " before it got the match (" + e.what() + ")", pid);
    }
  }
}

// A failed attempt: recorded (naming the worker by `pid`, 0: the slot's current one),
// and a fresh worker takes the slot. Returns the task to retry on it, if any.
std::optional<std::size_t> WorkerPool::Batch::fail(std::size_t slot, const std::string& reason, pid_t pid) {
  if (pid == 0) pid = pool_.workers_[slot].pid;
  const std::optional<std::size_t> retry =
      dispatch_.fail(slot, "worker " + std::to_string(slot + 1) + " (pid " + std::to_string(pid) + ") " + reason);
  // the retry (or the next match) goes to a fresh worker, started when it is sent
  if (pool_.workers_[slot].pid > 0) pool_.stop(slot, true);
  return retry;
}

void WorkerPool::Batch::fail_and_retry(std::size_t slot, const std::string& reason, pid_t pid) {
  if (const std::optional<std::size_t> retry = fail(slot, reason, pid)) send(slot, *retry);
}

// Waits until a busy worker sends something, a deadline passes or a signal arrives, and
// reads what came.
void WorkerPool::Batch::wait() {
  std::vector<pollfd> fds;
  std::vector<std::size_t> slots;
  Clock::time_point next_deadline = Clock::time_point::max();
  for (std::size_t slot = 0; slot < pool_.workers_.size(); ++slot) {
    if (!dispatch_.busy(slot)) continue;
    fds.push_back({pool_.workers_[slot].fd, POLLIN, 0});
    slots.push_back(slot);
    next_deadline = std::min(next_deadline, requests_[slot].deadline);
  }
  const int cancel_fd = pool_.options_.cancel_fd;
  if (cancel_fd >= 0) fds.push_back({cancel_fd, POLLIN, 0});
  const int n = ::poll(fds.data(), fds.size(), milliseconds_until(next_deadline));
  if (n < 0 && errno != EINTR) throw std::runtime_error(system_error("poll"));
  if (cancel_fd >= 0 && (fds.back().revents & POLLIN) != 0) on_signal();
  for (std::size_t i = 0; n > 0 && i < slots.size(); ++i) {
    if (fds[i].revents != 0 && dispatch_.busy(slots[i])) receive(slots[i]);
  }
}

// @throws Aborted when abort_now says so, after killing the workers.
void WorkerPool::Batch::on_signal() {
  // one read: poll said it will not block, and the descriptor need not be non-blocking
  char drained[64];
  [[maybe_unused]] const ssize_t ignored = ::read(pool_.options_.cancel_fd, drained, sizeof drained);
  if (pool_.options_.abort_now && pool_.options_.abort_now()) {
    pool_.stop_all();
    throw Aborted();
  }
}

void WorkerPool::Batch::receive(std::size_t slot) {
  Worker& worker = pool_.workers_[slot];
  char chunk[65536];
  const ssize_t got = ::read(worker.fd, chunk, sizeof chunk);
  if (got < 0 && errno == EINTR) return;
  if (got <= 0) {
    const pid_t pid = worker.pid;
    const std::string how = pool_.stop(slot, false);
    return fail_and_retry(slot, how + " while playing it", pid);
  }
  worker.buffer.append(chunk, static_cast<std::size_t>(got));
  const std::size_t end = worker.buffer.find('\n');
  if (end != std::string::npos) {
    const std::string line = worker.buffer.substr(0, end);
    worker.buffer.erase(0, end + 1);
    answer(slot, line);
  }
}

void WorkerPool::Batch::answer(std::size_t slot, const std::string& line) {
  Answer answer = read_answer(line, requests_[slot].id);
  if (!answer.played) return fail_and_retry(slot, answer.failure);
  dispatch_.record(slot, std::move(*answer.played));
}

void WorkerPool::Batch::check_deadlines() {
  const auto now = Clock::now();
  for (std::size_t slot = 0; slot < pool_.workers_.size(); ++slot) {
    if (dispatch_.busy(slot) && now >= requests_[slot].deadline) {
      fail_and_retry(slot, "did not finish it within the match timeout of " +
                               base::exact_text(pool_.options_.match_timeout_seconds) + " s (killed)");
    }
  }
}

std::vector<MatchOutcome> WorkerPool::play(const simcore::MatchConfig& config, std::span<const MatchTask> tasks) {
  // an empty slot (never needed, or its worker killed by an abort or a failure) gets a
  // worker when the batch sends it a match
  Batch batch(*this, config, tasks);
  return batch.run();
}

}  // namespace teamtune::execution
