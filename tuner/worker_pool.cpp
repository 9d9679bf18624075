#include "tuner/worker_pool.h"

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
#include <cstdio>
#include <cstring>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "tuner/worker.h"

extern char** environ;

namespace teamtune::tuner {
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
  if (options_.workers < 1) throw std::invalid_argument("--workers = " + std::to_string(options_.workers) + ": must be >= 1");
  if (options_.command.empty()) throw std::invalid_argument("worker pool: no worker command");
  workers_.resize(static_cast<std::size_t>(options_.workers));
  for (std::size_t slot = 0; slot < workers_.size(); ++slot) start(slot);
}

WorkerPool::~WorkerPool() {
  for (std::size_t slot = 0; slot < workers_.size(); ++slot) {
    if (workers_[slot].pid > 0) stop(slot, true);
  }
}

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

std::vector<MatchOutcome> WorkerPool::play(const simcore::MatchConfig& config, std::span<const MatchTask> tasks) {
  const nlohmann::json config_json = config.to_json();
  std::vector<MatchOutcome> outcomes(tasks.size());
  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < tasks.size(); ++i) pending.push_back(i);

  struct Assignment {
    bool active = false;
    std::size_t task = 0;
    long id = 0;
    Clock::time_point deadline;
  };
  std::vector<Assignment> busy(workers_.size());
  bool failed = false;
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.match_timeout_seconds));

  for (std::size_t slot = 0; slot < workers_.size(); ++slot) {
    if (workers_[slot].pid <= 0) start(slot);
  }

  std::function<void(std::size_t, std::size_t)> send;
  // a failed attempt: a fresh worker takes the slot and retries the match once
  auto fail = [&](std::size_t slot, const std::string& reason, pid_t pid = 0) {
    const std::size_t task = busy[slot].task;
    busy[slot].active = false;
    if (pid == 0) pid = workers_[slot].pid;
    outcomes[task].failures.push_back(tasks[task].label + ": worker " + std::to_string(slot + 1) + " (pid " +
                                      std::to_string(pid) + ") " + reason);
    if (workers_[slot].pid > 0) stop(slot, true);
    start(slot);
    if (outcomes[task].failures.size() < 2) {
      send(slot, task);
    } else {
      failed = true;
    }
  };
  send = [&](std::size_t slot, std::size_t task) {
    busy[slot] = {true, task, next_id_++, Clock::now() + timeout};
    try {
      send_all(workers_[slot].fd, encode_request(busy[slot].id, config_json, tasks[task]));
    } catch (const std::runtime_error& e) {
      // it died while idle: say how
      const pid_t pid = workers_[slot].pid;
      const std::string how = stop(slot, false);
      fail(slot, how + " before it got the match (" + e.what() + ")", pid);
    }
  };
  auto answer = [&](std::size_t slot, const std::string& line) {
    nlohmann::json response;
    try {
      response = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      return fail(slot, "sent a line that is not JSON");
    }
    if (!response.contains("id") || response["id"] != busy[slot].id) return fail(slot, "answered another request");
    if (response.contains("error")) return fail(slot, "reported: " + response["error"].get<std::string>());
    try {
      outcomes[busy[slot].task].played = played_match(response.at("result"));
      busy[slot].active = false;
    } catch (const std::exception& e) {
      fail(slot, std::string("sent a bad result (") + e.what() + ")");
    }
  };

  for (;;) {
    for (std::size_t slot = 0; slot < workers_.size(); ++slot) {
      if (!busy[slot].active && !failed && !pending.empty()) {
        const std::size_t task = pending.front();
        pending.pop_front();
        send(slot, task);
      }
    }
    std::vector<pollfd> fds;
    std::vector<std::size_t> slots;
    Clock::time_point next_deadline = Clock::time_point::max();
    for (std::size_t slot = 0; slot < workers_.size(); ++slot) {
      if (!busy[slot].active) continue;
      fds.push_back({workers_[slot].fd, POLLIN, 0});
      slots.push_back(slot);
      next_deadline = std::min(next_deadline, busy[slot].deadline);
    }
    if (fds.empty()) break;
    if (options_.cancel_fd >= 0) fds.push_back({options_.cancel_fd, POLLIN, 0});
    const int n = ::poll(fds.data(), fds.size(), milliseconds_until(next_deadline));
    if (n < 0 && errno != EINTR) throw std::runtime_error(system_error("poll"));
    if (options_.cancel_fd >= 0 && (fds.back().revents & POLLIN) != 0) {
      // one read: poll said it will not block, and the descriptor need not be non-blocking
      char drained[64];
      [[maybe_unused]] const ssize_t ignored = ::read(options_.cancel_fd, drained, sizeof drained);
      if (options_.abort_now && options_.abort_now()) {
        for (std::size_t slot = 0; slot < workers_.size(); ++slot) {
          if (workers_[slot].pid > 0) stop(slot, true);
        }
        throw Aborted();
      }
    }
    for (std::size_t i = 0; n > 0 && i < slots.size(); ++i) {
      const std::size_t slot = slots[i];
      if (fds[i].revents == 0 || !busy[slot].active) continue;
      char chunk[65536];
      const ssize_t got = ::read(workers_[slot].fd, chunk, sizeof chunk);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        const pid_t pid = workers_[slot].pid;
        const std::string how = stop(slot, false);
        fail(slot, how + " while playing it", pid);
        continue;
      }
      Worker& worker = workers_[slot];
      worker.buffer.append(chunk, static_cast<std::size_t>(got));
      const std::size_t end = worker.buffer.find('\n');
      if (end != std::string::npos) {
        const std::string line = worker.buffer.substr(0, end);
        worker.buffer.erase(0, end + 1);
        answer(slot, line);
      }
    }
    const auto now = Clock::now();
    for (std::size_t slot = 0; slot < workers_.size(); ++slot) {
      if (busy[slot].active && now >= busy[slot].deadline) {
        char seconds[32];
        std::snprintf(seconds, sizeof seconds, "%g", options_.match_timeout_seconds);
        fail(slot, std::string("did not finish it within the match timeout of ") + seconds + " s (killed)");
      }
    }
  }
  return outcomes;
}

}  // namespace teamtune::tuner
