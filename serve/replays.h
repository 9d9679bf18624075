// Stored matches played again on demand, for the replay viewer (docs/SERVE.md, "Watching a
// match"). The database keeps a match's seed, teams and state hash, not its frames: a
// replay plays it again in a worker process (`teamtune worker`, execution/worker.h) with the
// record switched on, and compares score and state hash with the stored ones.
//
// At most `at_once` replays play at the same time, each in its own worker process; up to
// `waiting` more wait in a queue, first come first served; beyond that a request is
// refused (ReplaysBusy) and nothing is queued. The `kept` replays finished last stay in
// memory (their viewer pages); a failed replay is reported once and then forgotten, so
// asking again tries again.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "db/records.h"
#include "simcore/match_config.h"
#include "execution/match_executor.h"
#include "tuner/match_plan.h"
#include "tuner/run_config.h"

namespace teamtune::serve {

struct ReplayOptions {
  // the worker program and its arguments, as tuner::WorkerPoolOptions::command
  std::vector<std::string> worker_command = {"/proc/self/exe", "worker"};
  int at_once = 1;  // replays played at the same time
  int waiting = 8;  // replays queued beyond those
  int kept = 8;     // finished replays kept for their pages
};

// The match of a stored trial: its position in the trial's matches, from 1.
struct ReplayKey {
  std::int64_t trial = 0;
  int match = 0;
  bool operator==(const ReplayKey&) const = default;
};

// What to play, made from the database only when the replay is new.
struct ReplayJob {
  simcore::MatchConfig config;
  tuner::MatchSlot slot;
  execution::MatchTask task;     // record switched on
  db::MatchRow stored;       // what the database holds of it
  double timeout_seconds = 0;
  std::string title;         // names it on its page, e.g. "trial 12 of run 'night' · match 3"
};

struct ReplayState {
  enum class Phase { kQueued, kRunning, kDone, kFailed };
  Phase phase = Phase::kQueued;
  db::MatchRow stored;                    // what the database holds of the match
  int ahead = 0;                          // queued: replays to play before it
  double seconds = 0;                     // running: since it started; done: how long it took
  std::optional<db::MatchRow> replayed;   // done: the match as played again
  std::optional<std::string> difference;  // done: how it differs from the stored one, if it does
  std::string error;                      // failed: why
};
const char* to_string(ReplayState::Phase phase);

// Thrown by ReplayQueue::state when the queue is full.
class ReplaysBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ReplayQueue {
 public:
  explicit ReplayQueue(ReplayOptions options);
  // Abandons the replays in flight (their workers are killed) and waits for its threads.
  ~ReplayQueue();
  ReplayQueue(const ReplayQueue&) = delete;
  ReplayQueue& operator=(const ReplayQueue&) = delete;

  // The replay of `key`; when there is none, queues one made by `make` (called without
  // the queue's lock, so it may read the database).
  // @throws ReplaysBusy when it would be queued and the queue is full; whatever `make` throws.
  ReplayState state(const ReplayKey& key, const std::function<ReplayJob()>& make);

  // The viewer page of a finished replay; null when it is not (or no longer) kept.
  std::shared_ptr<const std::string> page(const ReplayKey& key) const;

  const ReplayOptions& options() const;

 private:
  struct Impl;
  void close_pipes();
  std::unique_ptr<Impl> impl_;
};

}  // namespace teamtune::serve
