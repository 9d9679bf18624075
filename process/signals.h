// SIGINT and SIGTERM for the coordinator: the first asks to stop after the trial in
// flight, the second to stop at once (docs/TUNING.md,
// "Stopping, signals and failures").
#pragma once

namespace teamtune::process {

// What the coordinator asks between trials; tests fake it.
class StopRequests {
 public:
  virtual ~StopRequests() = default;
  virtual int count() const = 0;   // stop requests so far (signals received)
  virtual int signal() const = 0;  // the last signal's number, 0 if none
};

// Catches SIGINT and SIGTERM while it lives (the previous dispositions come back
// afterwards). A signal handler can only reach static storage, so the count lives
// there: one SignalWatch at a time per process.
class SignalWatch final : public StopRequests {
 public:
  SignalWatch();
  ~SignalWatch() override;
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;

  int count() const override;
  int signal() const override;
  // Becomes readable with every signal (a self-pipe), so a poll() that waits for
  // workers wakes up; the reader drains it.
  int fd() const;
};

// "SIGINT", "SIGTERM", or "signal N".
const char* signal_name(int signal);

}  // namespace teamtune::process
