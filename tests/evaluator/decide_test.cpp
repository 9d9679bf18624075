// Equation (1), the choice and its tie rule, maintain's hysteresis and the individual
// actions, on hand-built and random scenes.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "evaluator/evaluator.h"
#include "tests/evaluator/scene.h"

namespace teamtune::evaluator {
namespace {

// A scene in our midfield: our 7 at the ball, two teammates free ahead, opponents around.
WorldSituation midfield_scene() {
  WorldSituation w = test::empty_scene();
  w.ball = {0, 0};
  w.ours[6].position = {-0.6, 0};
  w.ours[8].position = {12, 8};
  w.ours[9].position = {12, -8};
  w.theirs[5].position = {8, 0};
  w.theirs[6].position = {20, 10};
  w.self = 7;
  return w;
}

Weights only(GoalId goal, double w = 1.0) {
  Weights weights;
  for (int s = 0; s < kSituationCount; ++s) weights.set(static_cast<TacticalSituation>(s), goal, w);
  return weights;
}

// u = p * sum_i w_i g_i(s^R) (equation 1); with expected_utility (on in the default file;
// the footnote to §2.4 of the Mainz Rolling Brains team description, RoboCup 2005) also
// + (1 - p) * sum_i w_i g_i(s^R of the failure).
TEST(Decide, UtilityIsEquationOneComputedByHand) {
  for (const bool expected : {false, true}) {
    std::mt19937_64 random(7);
    Weights weights = Weights::defaults();
    weights.set_settings({.expected_utility = expected});
    for (int n = 0; n < 100; ++n) {
      const WorldSituation w = test::random_scene(random);
      const Decision d = decide(w, weights, /*every=*/true);
      for (const RatedAction& rated : d.candidates) {
        ASSERT_TRUE(rated.rated);
        Prediction p = predict(rated.action, d.situation, w, d.ball);
        settle(p.result, w);
        settle(p.failure, w);
        double success = 0;
        double failure = 0;
        for (int g = 0; g < kGoalCount; ++g) {
          const auto goal = static_cast<GoalId>(g);
          success += weights.get(d.situation, goal) * goal_value(goal, p.result, w, rated.action);
          failure += weights.get(d.situation, goal) * goal_value(goal, p.failure, w, rated.action);
        }
        const double by_hand = p.success * success + (expected ? (1 - p.success) * failure : 0.0);
        EXPECT_DOUBLE_EQ(rated.probability, p.success);
        EXPECT_NEAR(rated.utility, by_hand, 1e-12) << rated.action.name() << (expected ? " (expected utility)" : "");
      }
    }
  }
}

TEST(Decide, ChoosesTheBestAndBranchAndBoundChoosesTheSame) {
  std::mt19937_64 random(11);
  for (int n = 0; n < 300; ++n) {
    const WorldSituation w = test::random_scene(random);
    const Decision all = decide(w, Weights::defaults(), true);
    const Decision fast = decide(w, Weights::defaults());
    ASSERT_EQ(all.action.form_code(), fast.action.form_code()) << n;
    ASSERT_EQ(all.utility, fast.utility);
    for (const RatedAction& rated : all.candidates) {
      ASSERT_LE(rated.utility, all.utility);
      if (rated.utility == all.utility) {
        ASSERT_GE(rated.action.form_code(), all.action.form_code());
      }
    }
  }
}

// decide() ranks candidates first by their outline: it must give the ball outcomes that
// predict() gives (the goals looking only at the ball are then exact) and never less p.
TEST(Decide, AnOutlineHasThePredictedBallOutcomesAndBoundsP) {
  std::mt19937_64 random(13);
  std::set<TeamActionKind> kinds;
  int below = 0;  // candidates whose outline bound is above their p
  for (int n = 0; n < 200; ++n) {
    const WorldSituation w = test::random_scene(random);
    const BallAnalysis ball = analyse_ball(w);
    for (int s = 0; s < kSituationCount; ++s) {
      const auto situation = static_cast<TacticalSituation>(s);
      const double kick_first = kick_first_max(situation, ball);
      for (const TeamAction& action : candidate_actions(situation, w, ball)) {
        const Outline o = outline(action, w, ball, kick_first);
        const Prediction p = predict(action, situation, w, ball);
        const Prediction deferred = predict(action, situation, w, ball, /*defer_race=*/true);
        ASSERT_EQ(o.success.ball, p.result.ball) << action.name();
        ASSERT_EQ(o.success.control, p.result.control) << action.name();
        ASSERT_EQ(o.failure.ball, p.failure.ball) << action.name();
        ASSERT_EQ(o.failure.control, p.failure.control) << action.name();
        ASSERT_GE(o.success_max, deferred.success) << action.name() << " " << situation_name(situation);
        ASSERT_GE(deferred.success, p.success);
        if (action.kind == TeamActionKind::kPress || action.kind == TeamActionKind::kFormation) {
          EXPECT_EQ(o.success_max, p.success) << "exact without a kick";
        }
        if (o.success_max > p.success) ++below;
        kinds.insert(action.kind);
      }
    }
  }
  EXPECT_EQ(kinds.size(), 6u) << "every kind of team action was outlined";
  EXPECT_GT(below, 0);
}

TEST(Decide, TiesGoToTheEarlierInTheCatalogue) {
  // every weight zero: every candidate's utility is 0
  const WorldSituation w = midfield_scene();
  const Decision d = decide(w, Weights{});
  ASSERT_GT(d.candidates.size(), 3u);
  EXPECT_EQ(d.action.form_code(), d.candidates.front().action.form_code());
  for (std::size_t i = 1; i < d.candidates.size(); ++i) {
    EXPECT_LT(d.candidates[i - 1].action.form_code(), d.candidates[i].action.form_code());  // catalogue order
  }
}

TEST(Decide, ASingleGoalPicksItsMaximiser) {
  // only possession: the safest ball action wins, i.e. the highest p among them
  const WorldSituation w = midfield_scene();
  const Decision d = decide(w, only(GoalId::kPossession), true);
  double best_p = 0;
  for (const RatedAction& r : d.candidates) {
    if (r.action.kind != TeamActionKind::kClear) best_p = std::max(best_p, r.probability);
  }
  EXPECT_NEAR(d.utility, best_p, 1e-12);
  EXPECT_EQ(d.situation, TacticalSituation::kOursMidfield);
  EXPECT_EQ(d.action.player, 7);
}

TEST(Decide, MaintainKeepsATeamActionAgainstASlightlyBetterOneOnly) {
  const WorldSituation base = midfield_scene();
  Weights weights = Weights::defaults();
  for (int s = 0; s < kSituationCount; ++s) weights.set(static_cast<TacticalSituation>(s), GoalId::kMaintain, 0.0);
  const Decision free = decide(base, weights, true);
  // the runner-up plan and its margin to the best
  const RatedAction* second = nullptr;
  for (const RatedAction& r : free.candidates) {
    if (r.action.code() != free.action.code() && (second == nullptr || r.utility > second->utility)) second = &r;
  }
  ASSERT_NE(second, nullptr);
  const double gap = free.utility - second->utility;
  ASSERT_GT(gap, 0.0);
  ASSERT_GT(second->probability, 0.0);
  WorldSituation held = base;
  held.previous_action = second->action.code();
  // a maintain bonus p * w larger than the gap keeps it; a smaller one lets the better one win
  for (const double factor : {2.0, 0.5}) {
    weights.set(free.situation, GoalId::kMaintain, factor * gap / second->probability);
    const Decision d = decide(held, weights);
    if (factor > 1) {
      EXPECT_EQ(d.action.code(), second->action.code()) << "kept";
    } else {
      EXPECT_EQ(d.action.code(), free.action.code()) << "dropped for the clearly better";
    }
  }
}

TEST(Decide, OnePlanGivesEveryPlayerItsPart) {
  WorldSituation w = midfield_scene();
  const TeamAction pass{TeamActionKind::kPass, 7, 9, kToFeet};
  const TacticalSituation s = TacticalSituation::kOursMidfield;
  EXPECT_EQ(individual_action(pass, s, 7, w).kind, IndividualKind::kKick);
  EXPECT_EQ(individual_action(pass, s, 7, w).style, KickStyle::kPass);
  EXPECT_EQ(individual_action(pass, s, 7, w).point, w.ours[8].position);
  EXPECT_EQ(individual_action(pass, s, 9, w).kind, IndividualKind::kReceive);
  EXPECT_EQ(individual_action(pass, s, 1, w).kind, IndividualKind::kGoalie);
  for (const int unum : {2, 3, 4, 5, 6, 8, 10, 11}) EXPECT_EQ(individual_action(pass, s, unum, w).kind, IndividualKind::kMoveTo);
  EXPECT_EQ(individual_action({TeamActionKind::kShoot, 7, 0, kCentre}, s, 7, w).style, KickStyle::kShot);
  EXPECT_EQ(individual_action({TeamActionKind::kClear, 7, 0, 0}, s, 7, w).style, KickStyle::kClear);
  EXPECT_EQ(individual_action({TeamActionKind::kDribble, 7, 0, kForward}, s, 7, w).kind, IndividualKind::kDribble);
  // press: the presser intercepts, the others mark, each a different opponent
  const TeamAction press{TeamActionKind::kPress, 7, 0, 0};
  EXPECT_EQ(individual_action(press, TacticalSituation::kTheirsMidfield, 7, w).kind, IndividualKind::kIntercept);
  std::set<int> marked;
  for (int unum = 2; unum <= 11; ++unum) {
    if (unum == 7) continue;
    const IndividualAction a = individual_action(press, TacticalSituation::kTheirsMidfield, unum, w);
    ASSERT_EQ(a.kind, IndividualKind::kMark) << unum;
    EXPECT_GE(a.unum, 2);
    marked.insert(a.unum);
  }
  EXPECT_EQ(marked.size(), 9u);
}

TEST(Decide, CandidatesFollowTheSituation) {
  const WorldSituation w = midfield_scene();
  const BallAnalysis ball = analyse_ball(w);
  std::set<TeamActionKind> ours, theirs, restart;
  for (const TeamAction& a : candidate_actions(TacticalSituation::kOursMidfield, w, ball)) ours.insert(a.kind);
  for (const TeamAction& a : candidate_actions(TacticalSituation::kTheirsMidfield, w, ball)) theirs.insert(a.kind);
  for (const TeamAction& a : candidate_actions(TacticalSituation::kTheirRestart, w, ball)) restart.insert(a.kind);
  EXPECT_EQ(ours, (std::set<TeamActionKind>{TeamActionKind::kPass, TeamActionKind::kDribble, TeamActionKind::kShoot,
                                            TeamActionKind::kClear}));
  EXPECT_EQ(theirs, (std::set<TeamActionKind>{TeamActionKind::kPress}));
  EXPECT_EQ(restart, (std::set<TeamActionKind>{TeamActionKind::kFormation}));
}

TEST(Decide, ProbabilityFallsWithAnOpponentInTheLane) {
  WorldSituation w = midfield_scene();
  const BallAnalysis ball = analyse_ball(w);
  const TeamAction pass{TeamActionKind::kPass, 7, 9, kToFeet};
  const double open = predict(pass, TacticalSituation::kOursMidfield, w, ball).success;
  w.theirs[7].position = w.ours[8].position * 0.5;  // half way along the pass
  const double blocked = predict(pass, TacticalSituation::kOursMidfield, w, analyse_ball(w)).success;
  EXPECT_GT(open, 0.8);
  EXPECT_LT(blocked, 0.2);
}

}  // namespace
}  // namespace teamtune::evaluator
