// The dispatcher's books, without a transport: task order, one retry, stop after a match
// failed twice while the matches in flight finish.
#include "execution/dispatch.h"

#include <gtest/gtest.h>

#include <vector>

namespace teamtune::tuner {
namespace {

std::vector<execution::MatchTask> tasks(int count) {
  std::vector<execution::MatchTask> list;
  for (int i = 0; i < count; ++i) list.push_back({static_cast<std::uint64_t>(i + 1), {}, {}, "match " + std::to_string(i + 1)});
  return list;
}

execution::PlayedMatch played(int goals) {
  execution::PlayedMatch match;
  match.score = {goals, 0};
  return match;
}

TEST(Dispatch, HandsOutTasksInOrderAndReturnsOutcomesInTaskOrder) {
  const std::vector<execution::MatchTask> list = tasks(3);
  execution::Dispatch dispatch(list, 2);
  EXPECT_EQ(dispatch.next_task(), 0U);
  dispatch.assign(0, 0);
  EXPECT_EQ(dispatch.next_task(), 1U);
  dispatch.assign(1, 1);
  EXPECT_TRUE(dispatch.busy(0) && dispatch.busy(1));
  // the second finishes first: its slot takes the third
  dispatch.record(1, played(2));
  EXPECT_FALSE(dispatch.busy(1));
  EXPECT_EQ(dispatch.next_task(), 2U);
  dispatch.assign(1, 2);
  dispatch.record(1, played(3));
  dispatch.record(0, played(1));
  EXPECT_FALSE(dispatch.any_busy());
  EXPECT_EQ(dispatch.next_task(), std::nullopt);
  const std::vector<execution::MatchOutcome> outcomes = dispatch.take_outcomes();
  ASSERT_EQ(outcomes.size(), 3U);
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(outcomes[i].played);
    EXPECT_EQ(outcomes[i].played->score[0], i + 1) << "outcome " << i << " is another task's";
  }
}

TEST(Dispatch, AFailedAttemptIsRetriedOnceAndKeepsItsReason) {
  const std::vector<execution::MatchTask> list = tasks(1);
  execution::Dispatch dispatch(list, 1);
  dispatch.assign(0, *dispatch.next_task());
  EXPECT_EQ(dispatch.fail(0, "worker 1 (pid 7) crashed"), 0U);
  EXPECT_FALSE(dispatch.busy(0));
  dispatch.assign(0, 0);
  dispatch.record(0, played(1));
  const std::vector<execution::MatchOutcome> outcomes = dispatch.take_outcomes();
  EXPECT_TRUE(outcomes[0].played);
  EXPECT_EQ(outcomes[0].failures, (std::vector<std::string>{"match 1: worker 1 (pid 7) crashed"}));
}

TEST(Dispatch, ASecondFailureStopsTheBatchButNotTheMatchesInFlight) {
  const std::vector<execution::MatchTask> list = tasks(4);
  execution::Dispatch dispatch(list, 2);
  dispatch.assign(0, *dispatch.next_task());
  dispatch.assign(1, *dispatch.next_task());
  const auto retry = dispatch.fail(0, "first");
  ASSERT_EQ(retry, 0U);
  dispatch.assign(0, *retry);
  EXPECT_EQ(dispatch.fail(0, "second"), std::nullopt);
  EXPECT_EQ(dispatch.next_task(), std::nullopt) << "tasks 3 and 4 must not start";
  EXPECT_TRUE(dispatch.busy(1));
  dispatch.record(1, played(2));
  const std::vector<execution::MatchOutcome> outcomes = dispatch.take_outcomes();
  EXPECT_FALSE(outcomes[0].played);
  EXPECT_EQ(outcomes[0].failures.size(), 2U);
  EXPECT_TRUE(outcomes[1].played);
  EXPECT_FALSE(outcomes[2].played);
  EXPECT_TRUE(outcomes[2].failures.empty());
}

}  // namespace
}  // namespace teamtune::tuner
