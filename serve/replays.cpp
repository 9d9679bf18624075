#include "serve/replays.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <list>
#include <mutex>
#include <system_error>
#include <thread>

#include "base/text.h"
#include "reports/html.h"
#include "reports/replay.h"
#include "tuner/objective.h"
#include "tuner/validation.h"
#include "execution/worker_pool.h"

namespace teamtune::serve {

const char* to_string(ReplayState::Phase phase) {
  switch (phase) {
    case ReplayState::Phase::kQueued: return "queued";
    case ReplayState::Phase::kRunning: return "running";
    case ReplayState::Phase::kDone: return "done";
    case ReplayState::Phase::kFailed: return "failed";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// the line above the viewer: how the match played again compares with the stored one
std::string banner(const ReplayKey& key, const ReplayJob& job, const std::optional<std::string>& difference) {
  const std::string back = " · <a href=\"/trials/" + std::to_string(key.trial) + "\">the trial</a>";
  if (difference) {
    return "Played again by teamtune serve, and it differs from the stored match: " + reports::escape_html(*difference) +
           back;
  }
  return "Played again by teamtune serve: the same score (" + std::to_string(job.stored.goals_for) + ":" +
         std::to_string(job.stored.goals_against) + " for the tuned team) and state hash " +
         base::hash_hex(job.stored.state_hash) + " as stored" + back;
}

}  // namespace

struct ReplayQueue::Impl {
  struct Entry {
    ReplayKey key;
    ReplayJob job;
    ReplayState state;
    Clock::time_point started;
    long finished_order = 0;  // when it finished, for forgetting the oldest
    std::shared_ptr<const std::string> page;
  };

  explicit Impl(ReplayOptions given) : options(std::move(given)) {}

  Entry* find(const ReplayKey& key) {
    const auto found = std::find_if(entries.begin(), entries.end(), [&key](const Entry& e) { return e.key == key; });
    return found == entries.end() ? nullptr : &*found;
  }

  // the state as a client sees it now; a failure is reported once, then forgotten
  ReplayState report(Entry& entry) {
    ReplayState shown = entry.state;
    shown.stored = entry.job.stored;
    if (shown.phase == ReplayState::Phase::kQueued) {
      shown.ahead = 0;
      for (const Entry& e : entries) {
        if (&e == &entry) break;
        if (e.state.phase == ReplayState::Phase::kQueued) ++shown.ahead;
      }
    } else if (shown.phase == ReplayState::Phase::kRunning) {
      shown.seconds = seconds_since(entry.started);
    } else if (shown.phase == ReplayState::Phase::kFailed) {
      entries.remove_if([&entry](const Entry& e) { return &e == &entry; });
    }
    return shown;
  }

  void play_queued(int cancel_fd) {
    for (;;) {
      std::unique_lock lock(mutex);
      Entry* entry = nullptr;
      wake.wait(lock, [&] {
        if (stopping) return true;
        for (Entry& e : entries) {
          if (e.state.phase == ReplayState::Phase::kQueued) {
            entry = &e;
            return true;
          }
        }
        return false;
      });
      if (stopping) return;
      entry->state.phase = ReplayState::Phase::kRunning;
      entry->started = Clock::now();
      const ReplayKey key = entry->key;
      const ReplayJob job = entry->job;
      lock.unlock();

      ReplayState done;
      std::shared_ptr<const std::string> page;
      try {
        execution::WorkerPoolOptions pool_options;
        pool_options.command = options.worker_command;
        pool_options.workers = 1;
        pool_options.match_timeout_seconds = job.timeout_seconds;
        pool_options.cancel_fd = cancel_fd;
        pool_options.abort_now = [] { return true; };
        execution::WorkerPool pool(std::move(pool_options));
        const std::vector<execution::MatchOutcome> outcomes = pool.play(job.config, std::span(&job.task, 1));
        const execution::MatchOutcome& outcome = outcomes.at(0);
        if (!outcome.played || !outcome.played->record) {
          done.phase = ReplayState::Phase::kFailed;
          done.error = outcome.failures.empty() ? job.task.label + ": not played" : outcome.failures.back();
        } else {
          done.phase = ReplayState::Phase::kDone;
          done.replayed = tuner::match_row(job.slot, job.stored.opponent, *outcome.played);
          done.difference = tuner::replay_difference(job.task, job.stored, *done.replayed);
          page = std::make_shared<const std::string>(reports::render_replay(
              *outcome.played->record, job.title, banner(key, job, done.difference), done.difference.has_value()));
        }
      } catch (const execution::Aborted&) {
        return;  // the server is stopping
      } catch (const std::exception& e) {
        done.phase = ReplayState::Phase::kFailed;
        done.error = e.what();
      }

      lock.lock();
      done.seconds = seconds_since(entry->started);
      entry->state = std::move(done);
      entry->page = std::move(page);
      entry->finished_order = ++finished;
      forget_oldest();
    }
  }

  // keeps the `kept` latest finished replays
  void forget_oldest() {
    const auto finished_entry = [](const Entry& e) {
      return e.state.phase == ReplayState::Phase::kDone || e.state.phase == ReplayState::Phase::kFailed;
    };
    while (std::count_if(entries.begin(), entries.end(), finished_entry) > options.kept) {
      auto oldest = entries.end();
      for (auto it = entries.begin(); it != entries.end(); ++it) {
        if (finished_entry(*it) && (oldest == entries.end() || it->finished_order < oldest->finished_order)) oldest = it;
      }
      entries.erase(oldest);
    }
  }

  ReplayOptions options;
  std::mutex mutex;
  std::condition_variable wake;
  std::list<Entry> entries;  // in arrival order; a list, so a runner's entry stays put
  long finished = 0;
  bool stopping = false;
  // one pipe per runner, written when stopping: its pool then abandons its match (a pool
  // drains the pipe it watches, so the runners cannot share one)
  std::vector<std::array<int, 2>> cancel_pipes;
  std::vector<std::thread> runners;
};

ReplayQueue::ReplayQueue(ReplayOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  const ReplayOptions& o = impl_->options;
  if (o.at_once < 1 || o.waiting < 0 || o.kept < 1) {
    throw std::invalid_argument("replays: at once " + std::to_string(o.at_once) + ", waiting " + std::to_string(o.waiting) +
                                ", kept " + std::to_string(o.kept) + ": must be >= 1, >= 0, >= 1");
  }
  for (int i = 0; i < o.at_once; ++i) {
    std::array<int, 2> ends{-1, -1};
    if (::pipe2(ends.data(), O_CLOEXEC) != 0) {
      const int error = errno;
      close_pipes();
      throw std::system_error(error, std::generic_category(), "pipe2");
    }
    impl_->cancel_pipes.push_back(ends);
  }
  for (const std::array<int, 2>& ends : impl_->cancel_pipes) {
    impl_->runners.emplace_back([this, fd = ends[0]] { impl_->play_queued(fd); });
  }
}

void ReplayQueue::close_pipes() {
  for (const std::array<int, 2>& ends : impl_->cancel_pipes) {
    ::close(ends[0]);
    ::close(ends[1]);
  }
  impl_->cancel_pipes.clear();
}

ReplayQueue::~ReplayQueue() {
  {
    const std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  for (const std::array<int, 2>& ends : impl_->cancel_pipes) {
    const char byte = 's';
    [[maybe_unused]] const ssize_t written = ::write(ends[1], &byte, 1);
  }
  impl_->wake.notify_all();
  for (std::thread& runner : impl_->runners) runner.join();
  close_pipes();
}

ReplayState ReplayQueue::state(const ReplayKey& key, const std::function<ReplayJob()>& make) {
  {
    const std::lock_guard lock(impl_->mutex);
    if (Impl::Entry* entry = impl_->find(key)) return impl_->report(*entry);
  }
  ReplayJob job = make();
  const std::lock_guard lock(impl_->mutex);
  // another request may have queued it meanwhile
  if (Impl::Entry* entry = impl_->find(key)) return impl_->report(*entry);
  const auto queued = std::count_if(impl_->entries.begin(), impl_->entries.end(), [](const Impl::Entry& e) {
    return e.state.phase == ReplayState::Phase::kQueued;
  });
  const auto running = std::count_if(impl_->entries.begin(), impl_->entries.end(), [](const Impl::Entry& e) {
    return e.state.phase == ReplayState::Phase::kRunning;
  });
  if (running >= impl_->options.at_once && queued >= impl_->options.waiting) {
    throw ReplaysBusy(std::to_string(running) + " replays playing and " + std::to_string(queued) +
                      " waiting, the most this server takes; ask again later");
  }
  Impl::Entry& entry = impl_->entries.emplace_back();
  entry.key = key;
  entry.job = std::move(job);
  impl_->wake.notify_one();
  return impl_->report(entry);
}

std::shared_ptr<const std::string> ReplayQueue::page(const ReplayKey& key) const {
  const std::lock_guard lock(impl_->mutex);
  Impl::Entry* entry = impl_->find(key);
  return entry ? entry->page : nullptr;
}

const ReplayOptions& ReplayQueue::options() const { return impl_->options; }

}  // namespace teamtune::serve
