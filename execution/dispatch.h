// The bookkeeping of one batch of matches spread over a fixed number of slots — worker
// processes now (worker_pool.h), MPI ranks later — without any transport: which task
// comes next, which slot plays which task, the outcomes in task order, and the failure
// rules of MatchExecutor::play. A failed attempt is tried once more; after a second
// failure of one match no further task of its group is handed out, while the matches
// already in flight (and their retries) are finished.
#pragma once

#include <cstddef>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "execution/match_executor.h"

namespace teamtune::execution {

class Dispatch {
 public:
  // `tasks` must outlive the dispatch.
  Dispatch(std::span<const MatchTask> tasks, std::size_t slots);

  // The next task not yet started, in task order; none when all are. After a match has
  // failed twice, the rest of its group (MatchTask::group) is not started.
  std::optional<std::size_t> next_task();
  // `slot` plays `task` from now on: a new one, or a retry.
  void assign(std::size_t slot, std::size_t task);
  bool busy(std::size_t slot) const { return assigned_[slot].has_value(); }
  bool any_busy() const;
  // The slot's match was played; the slot is idle again.
  void record(std::size_t slot, PlayedMatch played);
  // The slot's attempt failed; `attempt` says where it ran and why it failed, and is
  // stored after the match's label. The slot is idle again. Returns the task to try once
  // more, on a fresh worker, or none: it has failed twice.
  std::optional<std::size_t> fail(std::size_t slot, const std::string& attempt);

  // The outcomes, in task order; the dispatch is spent.
  std::vector<MatchOutcome> take_outcomes() { return std::move(outcomes_); }

 private:
  std::span<const MatchTask> tasks_;
  std::size_t next_ = 0;                              // the tasks before it were started
  std::vector<std::optional<std::size_t>> assigned_;  // by slot: the task it plays
  std::vector<MatchOutcome> outcomes_;
  std::set<int> failed_groups_;  // groups with a match that failed twice
};

}  // namespace teamtune::execution
