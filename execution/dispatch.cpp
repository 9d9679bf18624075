#include "execution/dispatch.h"

#include <algorithm>
#include <utility>

namespace teamtune::execution {
namespace {

// a match is played at most this often: once, and once more after a failure
constexpr std::size_t max_attempts = 2;

}  // namespace

Dispatch::Dispatch(std::span<const MatchTask> tasks, std::size_t slots)
    : tasks_(tasks), assigned_(slots), outcomes_(tasks.size()) {}

std::optional<std::size_t> Dispatch::next_task() {
  while (next_ < tasks_.size() && failed_groups_.count(tasks_[next_].group) != 0) ++next_;
  if (next_ == tasks_.size()) return std::nullopt;
  return next_++;
}

void Dispatch::assign(std::size_t slot, std::size_t task) { assigned_[slot] = task; }

bool Dispatch::any_busy() const {
  return std::any_of(assigned_.begin(), assigned_.end(), [](const std::optional<std::size_t>& task) { return task.has_value(); });
}

void Dispatch::record(std::size_t slot, PlayedMatch played) {
  outcomes_[assigned_[slot].value()].played = std::move(played);
  assigned_[slot].reset();
}

std::optional<std::size_t> Dispatch::fail(std::size_t slot, const std::string& attempt) {
  const std::size_t task = assigned_[slot].value();
  assigned_[slot].reset();
  std::vector<std::string>& failures = outcomes_[task].failures;
  failures.push_back(tasks_[task].label + ": " + attempt);
  if (failures.size() < max_attempts) return task;
  failed_groups_.insert(tasks_[task].group);
  return std::nullopt;
}

}  // namespace teamtune::execution
