// The decision tree of docs/DECISION.md on hand-built scenes.
#include <gtest/gtest.h>

#include "evaluator/situation.h"
#include "tests/evaluator/scene.h"

namespace teamtune::evaluator {
namespace {

using test::empty_scene;

TacticalSituation situation_of(const WorldSituation& w) { return classify(w, analyse_ball(w)); }

TEST(Situation, RestartsComeFirst) {
  WorldSituation w = empty_scene();
  w.ours[4].position = w.ball;  // ours by the race, but a restart decides
  w.restart = Restart::kOurs;
  EXPECT_EQ(situation_of(w), TacticalSituation::kOwnRestart);
  w.restart = Restart::kTheirs;
  EXPECT_EQ(situation_of(w), TacticalSituation::kTheirRestart);
}

TEST(Situation, PossessionByTheRaceCrossedWithTheThird) {
  const double third = WorldSituation{}.field.length / 6;
  const struct {
    double ball_x;
    TacticalSituation ours, loose, theirs;
  } rows[] = {
      {-third - 5, TacticalSituation::kOursDefence, TacticalSituation::kLooseDefence, TacticalSituation::kTheirsDefence},
      {0.0, TacticalSituation::kOursMidfield, TacticalSituation::kLooseMidfield, TacticalSituation::kTheirsMidfield},
      {third + 5, TacticalSituation::kOursAttack, TacticalSituation::kLooseAttack, TacticalSituation::kTheirsAttack},
  };
  for (const auto& row : rows) {
    WorldSituation w = empty_scene();
    w.ball = {row.ball_x, 0};
    // ours: our 7 is 1 m from the ball, their nearest 6 m
    w.ours[6].position = w.ball + Eigen::Vector2d(-1, 0);
    w.theirs[8].position = w.ball + Eigen::Vector2d(6, 0);
    EXPECT_EQ(situation_of(w), row.ours) << row.ball_x;
    // loose: both 3 m away
    w.ours[6].position = w.ball + Eigen::Vector2d(-3, 0);
    w.theirs[8].position = w.ball + Eigen::Vector2d(3, 0);
    EXPECT_EQ(situation_of(w), row.loose) << row.ball_x;
    // theirs: mirrored
    w.ours[6].position = w.ball + Eigen::Vector2d(-6, 0);
    w.theirs[8].position = w.ball + Eigen::Vector2d(1, 0);
    EXPECT_EQ(situation_of(w), row.theirs) << row.ball_x;
  }
}

TEST(Situation, TheRaceUsesThePossessionMargins) {
  WorldSituation w = empty_scene();
  w.ours[6].position = {-2.0, 0};
  const BallAnalysis equal = [&] {
    w.theirs[8].position = {2.0, 0};
    return analyse_ball(w);
  }();
  EXPECT_EQ(equal.our_first, 7);
  EXPECT_EQ(equal.their_first, 9);
  EXPECT_NEAR(equal.our_time, equal.their_time, 1e-12);
  EXPECT_EQ(equal.possession, Possession::kLoose);
  // one player further back: loose while the other is first by less than its margin
  // (kOursMargin for ours, the wider kTheirsMargin for theirs), then that team's
  for (const bool theirs_back : {true, false}) {
    int loose = 0, won = 0;
    for (double back = 0.0; back <= 3.0; back += 0.05) {
      w.ours[6].position = {theirs_back ? -2.0 : -2.0 - back, 0};
      w.theirs[8].position = {theirs_back ? 2.0 + back : 2.0, 0};
      const BallAnalysis a = analyse_ball(w);
      const bool beyond = theirs_back ? a.their_time > a.our_time + kOursMargin : a.our_time > a.their_time + kTheirsMargin;
      const Possession winner = theirs_back ? Possession::kOurs : Possession::kTheirs;
      EXPECT_EQ(a.possession, beyond ? winner : Possession::kLoose) << back;
      ++(beyond ? won : loose);
    }
    EXPECT_GT(loose, 0);
    EXPECT_GT(won, 0);
  }
}

TEST(Situation, OfOursAboutAsFastTheLowestNumberIsFirst) {
  WorldSituation w = empty_scene();
  w.ball = {0, 0};
  w.ours[9].position = {-9.2, 0.0};   // 10, the fastest
  w.ours[6].position = {0.0, -10.4};  // 7, 1.2 m further (0.7 s): 10 is first
  const BallAnalysis apart = analyse_ball(w);
  EXPECT_EQ(apart.our_first, 10);
  // 7 only 0.2 m further: within kFirstTie, and the lower number
  w.ours[6].position = {0.0, -9.4};
  const BallAnalysis near = analyse_ball(w);
  EXPECT_EQ(near.our_first, 7);
  EXPECT_GT(near.our_time, apart.our_time);  // its own time, not the fastest's
  EXPECT_LT(near.our_time, apart.our_time + kFirstTie);
  // a third within the tie of the fastest, with a lower number still: it is first
  w.ours[2].position = {0.0, 9.3};
  EXPECT_EQ(analyse_ball(w).our_first, 3);
  // possession is decided by the fastest: their player 0.52 m behind our 10 (0.32 s,
  // beyond kOursMargin) but only 0.42 m behind our 3 (0.26 s): ours
  w.theirs[8].position = {9.72, 0.0};
  EXPECT_EQ(analyse_ball(w).possession, Possession::kOurs);
}

TEST(Situation, TheGoalieDoesNotCountAsOurHolder) {
  WorldSituation w = empty_scene();
  w.ball = w.field.own_goal() + Eigen::Vector2d(1.0, 0);  // at our goalie's feet
  const BallAnalysis a = analyse_ball(w);
  EXPECT_NE(a.our_first, 1);
  EXPECT_GT(a.our_time, 1.0);
}

TEST(Situation, AMovingBallIsMetWhereItWillBe) {
  WorldSituation w = empty_scene();
  w.ball = {0, 0};
  w.ball_velocity = {3.0, 0};  // rolls about 6 m towards +x
  w.ours[6].position = {6.0, 1.0};
  const BallAnalysis a = analyse_ball(w);
  EXPECT_EQ(a.our_first, 7);
  EXPECT_GT(a.meeting_point.x(), 2.0);
  EXPECT_LT(a.our_time, 3.0);
}

TEST(Situation, NamesRoundTrip) {
  for (int s = 0; s < kSituationCount; ++s) {
    const auto situation = static_cast<TacticalSituation>(s);
    EXPECT_EQ(situation_from_name(situation_name(situation)), situation);
  }
  EXPECT_FALSE(situation_from_name("ours_penalty"));
}

}  // namespace
}  // namespace teamtune::evaluator
