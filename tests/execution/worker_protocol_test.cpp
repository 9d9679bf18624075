// The worker protocol's lines (execution/worker.h): the request lines a batch is written as,
// and what a response line says.
#include "execution/worker.h"

#include <gtest/gtest.h>

#include "measure/play_match.h"
#include "simcore/match.h"
#include "tuner/objective.h"
#include "tuner/run_config.h"

namespace teamtune::tuner {
namespace {

// Tasks between six different teams, each met several times: every new team is written
// while the line already holds the text of its other team.
std::vector<execution::MatchTask> tasks_between_many_teams() {
  std::vector<agent::TeamSpec> teams;
  for (int i = 0; i < 6; ++i) {
    agent::TeamSpec team = agent::parse_team_spec("mrb");
    team.weights.set(static_cast<evaluator::TacticalSituation>(0), static_cast<evaluator::GoalId>(0), 1.0 + i);
    team.name = "team " + std::to_string(i);
    teams.push_back(team);
  }
  std::vector<execution::MatchTask> tasks;
  for (int round = 0; round < 3; ++round) {
    for (std::size_t i = 0; i < teams.size(); ++i) {
      tasks.push_back({static_cast<std::uint64_t>(100 * round + i), teams[i], teams[(i + 1) % teams.size()], "", 0});
    }
  }
  return tasks;
}

TEST(RequestWriter, WritesEachTasksSeedConfigAndTeams) {
  simcore::MatchConfig config;
  config.referee.half_seconds = 7;
  execution::RequestWriter writer(config);
  const std::vector<execution::MatchTask> tasks = tasks_between_many_teams();
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const std::string line = writer.line(static_cast<long>(i) + 5, tasks[i]);
    ASSERT_EQ(line.back(), '\n');
    const nlohmann::json request = nlohmann::json::parse(line);
    EXPECT_EQ(request.at("id"), static_cast<long>(i) + 5);
    EXPECT_EQ(request.at("seed"), tasks[i].seed);
    EXPECT_EQ(request.at("config"), config.to_json());
    EXPECT_EQ(request.at("left"), team_to_json(tasks[i].left)) << "task " << i;
    EXPECT_EQ(request.at("right"), team_to_json(tasks[i].right)) << "task " << i;
    EXPECT_FALSE(request.contains("record")) << "task " << i;
  }
}

// A task that asks for the record gets it back, through the worker's whole round trip,
// and the match is the same as unrecorded: the score and the state hash.
TEST(RequestWriter, ARecordedMatchComesBackWithItsRecordAndTheSameResult) {
  simcore::MatchConfig config;
  config.referee.half_seconds = 2;
  execution::RequestWriter writer(config);
  execution::MatchTask task{5, agent::parse_team_spec("mrb"), agent::parse_team_spec("chaser"), "", 0};
  const execution::Answer plain = execution::read_answer(execution::answer_request(writer.line(1, task)), 1);
  task.record = true;
  const std::string line = writer.line(2, task);
  EXPECT_EQ(nlohmann::json::parse(line).at("record"), true);
  const execution::Answer recorded = execution::read_answer(execution::answer_request(line), 2);
  ASSERT_TRUE(plain.played && recorded.played) << plain.failure << recorded.failure;
  EXPECT_FALSE(plain.played->record);
  ASSERT_TRUE(recorded.played->record);
  EXPECT_EQ(recorded.played->record->at("seed"), 5);
  EXPECT_GT(recorded.played->record->at("frames").size(), 10U);
  EXPECT_EQ(recorded.played->hash, plain.played->hash);
  EXPECT_EQ(recorded.played->score, plain.played->score);
}

// The learned kick goes to the worker with its team: the worker's match is the
// in-process one, and it is not the hand-coded team's.
TEST(RequestWriter, TheLearnedKickTravelsWithItsTeam) {
  simcore::MatchConfig config;
  config.referee.half_seconds = 20;
  execution::RequestWriter writer(config);
  const execution::MatchTask learned{3, agent::parse_team_spec("mrb-learned"), agent::parse_team_spec("simple"), "", 0};
  const execution::MatchTask hand_coded{3, agent::parse_team_spec("mrb"), agent::parse_team_spec("simple"), "", 0};
  const std::string line = writer.line(1, learned);
  EXPECT_EQ(nlohmann::json::parse(line).at("left").at("kick"), "learned");
  EXPECT_FALSE(nlohmann::json::parse(writer.line(2, hand_coded)).at("left").contains("kick"));
  const execution::Answer worker = execution::read_answer(execution::answer_request(line), 1);
  ASSERT_TRUE(worker.played) << worker.failure;
  const simcore::MatchResult here = simcore::Match(config, 3, learned.left, learned.right).run();
  EXPECT_EQ(worker.played->hash, here.hash);
  EXPECT_NE(here.hash, simcore::Match(config, 3, hand_coded.left, hand_coded.right).run().hash);
}

TEST(ReadAnswer, TellsAPlayedMatchFromEveryKindOfFailure) {
  simcore::MatchConfig config;
  config.referee.half_seconds = 1;
  const agent::TeamSpec mrb = agent::parse_team_spec("mrb");
  const simcore::MatchResult result = measure::play_match(config, 3, mrb, mrb).result;
  const std::string good = nlohmann::json{{"id", 9}, {"result", result.to_json()}}.dump();

  const execution::Answer played = execution::read_answer(good, 9);
  ASSERT_TRUE(played.played.has_value()) << played.failure;
  EXPECT_EQ(played.played->hash, result.hash);
  EXPECT_EQ(execution::read_answer(good, 8).failure, "answered another request");
  EXPECT_EQ(execution::read_answer("{\"id\": 9, \"error\": \"boom\"}", 9).failure, "reported: boom");
  EXPECT_EQ(execution::read_answer("not json", 9).failure, "sent a line that is not JSON");
  EXPECT_EQ(execution::read_answer("{\"id\": 9, \"result\": {}}", 9).failure.rfind("sent a bad result (", 0), 0u);
}

}  // namespace
}  // namespace teamtune::tuner
