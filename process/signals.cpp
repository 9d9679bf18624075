#include "process/signals.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <stdexcept>

namespace teamtune::process {
namespace {

std::atomic<int> g_count{0};
std::atomic<int> g_signal{0};
std::atomic<bool> g_active{false};
int g_pipe[2] = {-1, -1};
struct sigaction g_previous_int;
struct sigaction g_previous_term;

extern "C" void on_stop_signal(int number) {
  const int saved = errno;
  g_signal.store(number);
  g_count.fetch_add(1);
  const char byte = 1;
  [[maybe_unused]] const ssize_t ignored = ::write(g_pipe[1], &byte, 1);
  errno = saved;
}

}  // namespace

SignalWatch::SignalWatch() {
  if (g_active.exchange(true)) throw std::logic_error("SignalWatch: one at a time per process");
  if (::pipe2(g_pipe, O_CLOEXEC | O_NONBLOCK) != 0) {
    g_active = false;
    throw std::runtime_error("SignalWatch: pipe2 failed");
  }
  g_count = 0;
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a blocking call returns EINTR
  ::sigaction(SIGINT, &action, &g_previous_int);
  ::sigaction(SIGTERM, &action, &g_previous_term);
}

SignalWatch::~SignalWatch() {
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
  ::close(g_pipe[0]);
  ::close(g_pipe[1]);
  g_pipe[0] = g_pipe[1] = -1;
  g_active = false;
}

int SignalWatch::count() const { return g_count.load(); }
int SignalWatch::signal() const { return g_signal.load(); }
int SignalWatch::fd() const { return g_pipe[0]; }

const char* signal_name(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case 0: return "none";
    default: return "another signal";
  }
}

}  // namespace teamtune::process
