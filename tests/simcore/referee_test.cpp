// The referee from constructed scenes: every restart, the right team to play,
// opponents cleared, goals, halves and the end (docs/SIMULATOR.md, "Referee").
#include <gtest/gtest.h>

#include <set>

#include "tests/simcore/scene.h"

namespace teamtune::simcore {
namespace {

using testing::park_everyone;
using testing::passive_match;
using testing::step_seconds;

class RefereeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    match_ = passive_match(config_, 11);
    match_->set_mode(GameMode::kPlayOn, Side::kLeft);
    park_everyone(*match_);
  }
  Eigen::Vector2d player_xy(Side side, int unum) const {
    return match_->physics().position(player_body(match_->player_index(side, unum))).head<2>();
  }
  Eigen::Vector2d ball_xy() const { return match_->physics().position(kBallBody).head<2>(); }
  double half_length() const { return match_->field().half_length(); }
  double half_width() const { return match_->field().half_width(); }
  // every player of `side` is at least the free-kick distance from `spot`
  void expect_cleared(Side side, const Eigen::Vector2d& spot) const {
    for (int unum = 1; unum <= config_.player.per_team; ++unum) {
      EXPECT_GE((player_xy(side, unum) - spot).norm(), config_.referee.free_kick_distance)
          << side_name(side) << " " << unum;
    }
  }
  void roll_ball(const Eigen::Vector2d& from, const Eigen::Vector2d& velocity) {
    const double r = config_.ball.radius;
    match_->place_ball({from.x(), from.y(), r}, {velocity.x(), velocity.y(), 0});
  }
  // steps until the mode changes (or `seconds` pass)
  void step_until_mode_changes(double seconds) {
    const GameMode mode = match_->state().mode;
    const int steps = steps_of(seconds, config_.physics);
    for (int i = 0; i < steps && match_->state().mode == mode; ++i) match_->step();
  }

  MatchConfig config_;
  std::unique_ptr<Match> match_;
};

TEST_F(RefereeTest, BallOverTheSideLineGivesAKickInToTheOtherTeamWithOpponentsCleared) {
  match_->place_player(Side::kLeft, 4, {3, half_width() - 2});   // the team that touched it
  match_->place_player(Side::kRight, 6, {-1, half_width() - 1}); // the team to throw in
  match_->set_last_toucher(Side::kLeft, 4);
  roll_ball({2, half_width() - 0.3}, {0, 3});
  step_until_mode_changes(2.0);
  EXPECT_EQ(match_->state().mode, GameMode::kKickIn);
  EXPECT_EQ(match_->state().mode_side, Side::kRight);
  EXPECT_NEAR(ball_xy().y(), half_width(), 1e-9);
  EXPECT_NEAR(ball_xy().x(), 2.0, 0.2);
  expect_cleared(Side::kLeft, ball_xy());
  EXPECT_LT((player_xy(Side::kRight, 6) - ball_xy()).norm(), 5.0) << "the team to play is not moved";
  EXPECT_EQ(match_->state().tally.kick_ins, 1);
  EXPECT_EQ(match_->state().tally.teams[0].outs, 1);
}

TEST_F(RefereeTest, BallOverTheGoalLineOffTheAttackerGivesAGoalKick) {
  match_->place_player(Side::kLeft, 9, {half_length() - 8, 10});
  match_->set_last_toucher(Side::kLeft, 9);
  roll_ball({half_length() - 0.3, 10}, {3, 0});
  step_until_mode_changes(2.0);
  EXPECT_EQ(match_->state().mode, GameMode::kGoalKick);
  EXPECT_EQ(match_->state().mode_side, Side::kRight);
  EXPECT_NEAR(ball_xy().x(), half_length() - 5.0, 1e-9);
  EXPECT_NEAR(ball_xy().y(), 0.0, 1e-9);
  expect_cleared(Side::kLeft, ball_xy());
  // and out of the penalty area
  const Eigen::Vector2d attacker = player_xy(Side::kLeft, 9);
  EXPECT_FALSE(attacker.x() > half_length() - config_.field.penalty_area_depth &&
               std::abs(attacker.y()) < config_.field.penalty_area_width / 2);
}

TEST_F(RefereeTest, BallOverTheGoalLineOffTheDefenderGivesACorner) {
  match_->place_player(Side::kRight, 3, {half_length() - 3, -12});
  match_->set_last_toucher(Side::kRight, 3);
  roll_ball({half_length() - 0.3, -12}, {3, 0});
  step_until_mode_changes(2.0);
  EXPECT_EQ(match_->state().mode, GameMode::kCornerKick);
  EXPECT_EQ(match_->state().mode_side, Side::kLeft);
  EXPECT_NEAR(ball_xy().x(), half_length() - 0.05, 1e-9);
  EXPECT_NEAR(ball_xy().y(), -(half_width() - 0.05), 1e-9);
  expect_cleared(Side::kRight, ball_xy());
}

TEST_F(RefereeTest, GoalCountsForTheAttackersAndTheConcedingTeamKicksOff) {
  match_->place_player(Side::kLeft, 10, {half_length() - 6, 0});
  match_->place_player(Side::kLeft, 11, {0.5, 2});  // will be in the circle at the kick-off
  match_->set_last_toucher(Side::kLeft, 10);
  roll_ball({half_length() - 1, 1.0}, {4, 0});
  step_until_mode_changes(1.0);
  ASSERT_EQ(match_->state().mode, GameMode::kGoal);
  EXPECT_EQ(match_->state().mode_side, Side::kLeft);
  EXPECT_EQ(match_->state().score[0], 1);
  EXPECT_EQ(match_->state().score[1], 0);
  ASSERT_EQ(match_->state().tally.goals.size(), 1U);
  EXPECT_EQ(match_->state().tally.goals[0].scorer, 10);
  EXPECT_FALSE(match_->state().tally.goals[0].own_goal);
  const double goal_time = match_->time();
  step_until_mode_changes(config_.referee.goal_pause + 0.5);
  EXPECT_NEAR(match_->time() - goal_time, config_.referee.goal_pause, 0.011);
  EXPECT_EQ(match_->state().mode, GameMode::kKickOff);
  EXPECT_EQ(match_->state().mode_side, Side::kRight);
  EXPECT_NEAR(ball_xy().norm(), 0.0, 1e-9);
  expect_cleared(Side::kLeft, {0, 0});
  for (int unum = 1; unum <= config_.player.per_team; ++unum) {
    EXPECT_LE(player_xy(Side::kLeft, unum).x(), 0.0);
    EXPECT_GE(player_xy(Side::kRight, unum).x(), 0.0);
  }
}

TEST_F(RefereeTest, OwnGoalIsCreditedToTheOtherTeam) {
  match_->set_last_toucher(Side::kLeft, 2);
  roll_ball({-half_length() + 1, 0}, {-4, 0});
  step_until_mode_changes(1.0);
  ASSERT_EQ(match_->state().mode, GameMode::kGoal);
  EXPECT_EQ(match_->state().mode_side, Side::kRight);
  EXPECT_EQ(match_->state().score[1], 1);
  EXPECT_TRUE(match_->state().tally.goals.at(0).own_goal);
}

TEST_F(RefereeTest, BallOverTheCrossbarIsNotAGoal) {
  match_->set_last_toucher(Side::kLeft, 9);
  const double r = config_.ball.radius;
  match_->place_ball({half_length() - 1, 0, config_.field.goal_height + 0.3 + r}, {6, 0, 0.5});
  step_until_mode_changes(2.0);
  EXPECT_EQ(match_->state().mode, GameMode::kGoalKick);
  EXPECT_EQ(match_->state().score[0], 0);
}

TEST_F(RefereeTest, RestartWaitsForItsPauseThenPlaysOnAtTheFirstTouchOfTheTeamToPlay) {
  match_->set_last_toucher(Side::kLeft, 4);
  roll_ball({0, half_width() - 0.3}, {0, 3});
  step_until_mode_changes(2.0);
  ASSERT_EQ(match_->state().mode, GameMode::kKickIn);
  const double kick_in_start = match_->time();
  const Eigen::Vector2d spot = ball_xy();
  // a right player pushes against the ball straight away: it is held during the pause
  match_->place_player(Side::kRight, 5, {spot.x(), spot.y() - 0.33}, {0, 1.0, 0});
  step_seconds(*match_, 0.5);
  EXPECT_EQ(match_->state().mode, GameMode::kKickIn);
  EXPECT_NEAR((ball_xy() - spot).norm(), 0.0, 1e-9);
  // the touch that lasts beyond the pause puts the ball in play
  step_until_mode_changes(1.0);
  EXPECT_EQ(match_->state().mode, GameMode::kPlayOn);
  EXPECT_GE(match_->time() - kick_in_start, config_.referee.restart_pause);
  EXPECT_LT(match_->time() - kick_in_start, config_.referee.restart_pause + 0.02);
}

TEST_F(RefereeTest, OpponentsCannotTakeARestart) {
  match_->set_last_toucher(Side::kLeft, 4);
  roll_ball({0, half_width() - 0.3}, {0, 3});
  step_until_mode_changes(2.0);
  ASSERT_EQ(match_->state().mode, GameMode::kKickIn);
  ASSERT_EQ(match_->state().mode_side, Side::kRight);
  // a left player dropped next to the ball is sent back beyond the free-kick distance
  const Eigen::Vector2d spot = ball_xy();
  match_->place_player(Side::kLeft, 5, {spot.x(), spot.y() - 0.33}, {0, 1.0, 0});
  step_seconds(*match_, 2.0);
  EXPECT_EQ(match_->state().mode, GameMode::kKickIn);
  expect_cleared(Side::kLeft, spot);
}

TEST_F(RefereeTest, GoalKickIsInPlayOnceTheBallLeavesThePenaltyArea) {
  match_->set_last_toucher(Side::kRight, 9);
  roll_ball({-half_length() + 0.3, 8}, {-3, 0});
  step_until_mode_changes(2.0);
  ASSERT_EQ(match_->state().mode, GameMode::kGoalKick);
  ASSERT_EQ(match_->state().mode_side, Side::kLeft);
  step_seconds(*match_, config_.referee.restart_pause + 0.1);
  const Eigen::Vector2d spot = ball_xy();
  match_->place_player(Side::kLeft, 2, {spot.x() - 0.34, spot.y()}, {2.0, 0, 0});
  step_seconds(*match_, 0.3);
  EXPECT_EQ(match_->state().mode, GameMode::kGoalKick) << "touched but still inside the area";
  EXPECT_TRUE(match_->state().restart_taken);
  roll_ball({-half_length() + 15, 0}, {5, 0});
  step_until_mode_changes(2.0);
  EXPECT_EQ(match_->state().mode, GameMode::kPlayOn);
}

TEST_F(RefereeTest, UntouchedRestartBecomesADropBallAfterThirtySeconds) {
  match_->set_last_toucher(Side::kLeft, 4);
  roll_ball({5, half_width() - 0.3}, {0, 3});
  step_until_mode_changes(2.0);
  ASSERT_EQ(match_->state().mode, GameMode::kKickIn);
  const double start = match_->time();
  step_until_mode_changes(config_.referee.drop_ball_time + 1);
  EXPECT_EQ(match_->state().mode, GameMode::kPlayOn);
  EXPECT_NEAR(match_->time() - start, config_.referee.drop_ball_time, 0.011);
  EXPECT_EQ(match_->state().tally.drop_balls, 1);
  expect_cleared(Side::kLeft, ball_xy());
  expect_cleared(Side::kRight, ball_xy());
}

TEST_F(RefereeTest, DroppedBallIsNeverInsideAPenaltyArea) {
  match_->set_last_toucher(Side::kLeft, 9);
  roll_ball({half_length() - 0.3, 10}, {3, 0});
  step_until_mode_changes(2.0);
  ASSERT_EQ(match_->state().mode, GameMode::kGoalKick);
  step_until_mode_changes(config_.referee.drop_ball_time + 1);
  ASSERT_EQ(match_->state().mode, GameMode::kPlayOn);
  EXPECT_LT(ball_xy().x(), half_length() - config_.field.penalty_area_depth);
}

TEST(RefereeMatchTest, KickOffCoinTossHalfTimeSwitchAndGameOver) {
  MatchConfig config;
  config.referee.half_seconds = 4;
  std::set<Side> first_kick_offs;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    auto match = passive_match(config, seed);
    EXPECT_EQ(match->state().mode, GameMode::kBeforeKickOff);
    step_seconds(*match, config.referee.wait_before_kick_off);
    ASSERT_EQ(match->state().mode, GameMode::kKickOff);
    const Side first = match->state().mode_side;
    first_kick_offs.insert(first);
    EXPECT_EQ(match->game_time(), 0.0) << "the clock stands still before kick-off";
    // nobody touches the ball: a drop ball would come after 30 s, but the half ends first
    while (match->state().half == 1) match->step();
    EXPECT_EQ(match->state().mode, GameMode::kBeforeKickOff);
    EXPECT_NEAR(match->game_time(), config.referee.half_seconds, 1e-9);
    step_seconds(*match, config.referee.wait_before_kick_off);
    EXPECT_EQ(match->state().mode, GameMode::kKickOff);
    EXPECT_EQ(match->state().mode_side, other(first)) << "the other team kicks off the second half";
    while (!match->finished()) match->step();
    EXPECT_EQ(match->state().mode, GameMode::kGameOver);
    EXPECT_NEAR(match->game_time(), 2 * config.referee.half_seconds, 1e-9);
    const MatchResult result = match->result();
    EXPECT_NEAR(result.game_seconds, 8.0, 1e-9);
  }
  EXPECT_EQ(first_kick_offs.size(), 2U) << "the coin toss picks both sides over 12 seeds";
}

TEST(RefereeMatchTest, KickOffKeepsTeamsInTheirHalvesAndOpponentsOutOfTheCircle) {
  MatchConfig config;
  auto match = passive_match(config, 4);
  step_seconds(*match, config.referee.wait_before_kick_off);
  ASSERT_EQ(match->state().mode, GameMode::kKickOff);
  const Side kicking = match->state().mode_side;
  // an opponent walks into the circle and across the line: the referee puts it back
  const Side defending = other(kicking);
  match->place_player(defending, 7, {0.5 * frame_sign(kicking), 1.0});
  match->step();
  const Eigen::Vector2d where = match->physics().position(player_body(match->player_index(defending, 7))).head<2>();
  EXPECT_GE(where.norm(), config.referee.free_kick_distance);
  EXPECT_LE(frame_sign(defending) * where.x(), 0.0);
}

}  // namespace
}  // namespace teamtune::simcore
