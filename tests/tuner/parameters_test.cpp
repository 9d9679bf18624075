// The parameterisation: anchors remove the per-situation scale, the scaled start plays
// the same matches bit for bit, bounds and names are checked.
#include "tuner/parameters.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "simcore/match.h"

namespace teamtune::tuner {
namespace {

using evaluator::GoalId;
using evaluator::kGoalCount;
using evaluator::kSituationCount;
using evaluator::TacticalSituation;
using evaluator::Weights;

std::vector<TacticalSituation> all_situations() { return parse_situations({}, "test"); }
std::vector<GoalId> all_goals() { return parse_goals({}, "test"); }

TEST(ParameterSpace, AllWeightsLoseOneDimensionPerSituation) {
  const ParameterSpace space(Weights::defaults(), all_situations(), all_goals(), 0, 1);
  EXPECT_EQ(space.dimension(), kSituationCount * (kGoalCount - 1));
  ASSERT_EQ(space.anchors().size(), static_cast<std::size_t>(kSituationCount));
  for (const Anchor& anchor : space.anchors()) {
    // the anchor is the situation's largest weight, scaled into (upper/2, upper]
    for (int g = 0; g < kGoalCount; ++g) {
      EXPECT_LE(Weights::defaults().get(anchor.situation, static_cast<GoalId>(g)),
                Weights::defaults().get(anchor.situation, anchor.goal));
    }
    EXPECT_GT(anchor.value, 0.5);
    EXPECT_LE(anchor.value, 1.0);
    EXPECT_EQ(anchor.value, space.base().get(anchor.situation, anchor.goal));
    for (const Coordinate& c : space.coordinates()) {
      EXPECT_FALSE(c.situation == anchor.situation && c.goal == anchor.goal);
    }
  }
}

TEST(ParameterSpace, ScalingIsAnExactPowerOfTwo) {
  Weights start = Weights::defaults();
  for (int g = 0; g < kGoalCount; ++g) start.set(TacticalSituation::kOursAttack, static_cast<GoalId>(g), 0.1 * g);
  start.set(TacticalSituation::kOursAttack, GoalId::kShotChance, 3.7);  // largest: scaled by 1/4
  const ParameterSpace space(start, all_situations(), all_goals(), 0, 1);
  for (const Anchor& anchor : space.anchors()) {
    for (int g = 0; g < kGoalCount; ++g) {
      const double original = start.get(anchor.situation, static_cast<GoalId>(g));
      EXPECT_EQ(space.base().get(anchor.situation, static_cast<GoalId>(g)), std::ldexp(original, anchor.exponent));
    }
    if (anchor.situation == TacticalSituation::kOursAttack) {
      EXPECT_EQ(anchor.goal, GoalId::kShotChance);
      EXPECT_EQ(anchor.exponent, -2);
      EXPECT_EQ(anchor.value, 0.925);
    }
  }
}

TEST(ParameterSpace, StartPointGivesTheStartWeightsInTheirOwnUnits) {
  const ParameterSpace space(Weights::defaults(), all_situations(), all_goals(), 0, 1);
  EXPECT_TRUE(space.clamped().empty());
  EXPECT_FALSE(space.scaled_rows().empty());
  EXPECT_NE(space.base().values(), Weights::defaults().values());
  EXPECT_EQ(space.weights(space.start_point()).values(), Weights::defaults().values());
  for (const double x : space.start_point()) {
    EXPECT_GE(x, 0.0);
    EXPECT_LE(x, 1.0);
  }
}

TEST(ParameterSpace, FixedNonZeroWeightsKeepTheScaleButTheRowIsStillScaledIntoTheBounds) {
  // only three goals of one situation: a fixed non-zero weight keeps the row's scale, so
  // there is no anchor; the whole row is halved, which brings its largest (fixed) weight
  // 3 and the selected 2.5 into the bounds [0, 2]
  Weights start = Weights::defaults();
  for (int g = 0; g < kGoalCount; ++g) start.set(TacticalSituation::kOursAttack, static_cast<GoalId>(g), 0.25);
  start.set(TacticalSituation::kOursAttack, GoalId::kBallNearOpponentGoal, 3.0);
  start.set(TacticalSituation::kOursAttack, GoalId::kShotChance, 2.5);
  const ParameterSpace space(start, parse_situations({"ours_attack"}, "test"),
                             parse_goals({"shot_chance", "possession", "maintain"}, "test"), 0, 2);
  EXPECT_EQ(space.dimension(), 3);
  EXPECT_TRUE(space.anchors().empty());
  EXPECT_TRUE(space.clamped().empty());
  ASSERT_EQ(space.scaled_rows().size(), 1u);
  EXPECT_EQ(space.scaled_rows()[0].exponent, -1);
  EXPECT_EQ(space.base().get(TacticalSituation::kOursAttack, GoalId::kBallNearOpponentGoal), 1.5);
  EXPECT_EQ(space.start_point(), (std::vector<double>{0.125, 1.25, 0.125}));
  // the other rows are as given
  EXPECT_EQ(space.base().values()[0], start.values()[0]);
  // a point's weights are in the start's units: coordinates doubled, the fixed weights kept
  const std::vector<double> x{0.5, 2.0, 0.0};
  const Weights w = space.weights(x);
  EXPECT_EQ(w.get(TacticalSituation::kOursAttack, GoalId::kPossession), 1.0);
  EXPECT_EQ(w.get(TacticalSituation::kOursAttack, GoalId::kShotChance), 4.0);
  EXPECT_EQ(w.get(TacticalSituation::kOursAttack, GoalId::kMaintain), 0.0);
  EXPECT_EQ(w.get(TacticalSituation::kOursAttack, GoalId::kBallNearOpponentGoal), 3.0);
  EXPECT_EQ(w.get(TacticalSituation::kOursAttack, GoalId::kDefensiveShape), 0.25);
}

TEST(ParameterSpace, StartWeightsBelowTheLowerBoundAreClamped) {
  Weights start = Weights::defaults();
  for (int g = 0; g < kGoalCount; ++g) start.set(TacticalSituation::kOwnRestart, static_cast<GoalId>(g), 0.5);
  start.set(TacticalSituation::kOwnRestart, GoalId::kShotChance, 0.0);
  const ParameterSpace space(start, parse_situations({"own_restart"}, "test"), parse_goals({"shot_chance"}, "test"),
                             0.1, 1);
  ASSERT_EQ(space.clamped().size(), 1u);
  EXPECT_EQ(space.start_point()[0], 0.1);
}

TEST(ParameterSpace, NegativeZeroIsWrittenAsZero) {
  const ParameterSpace space(Weights::defaults(), parse_situations({"ours_attack"}, "test"),
                             parse_goals({"possession"}, "test"), 0, 1);
  const double x = -0.0;
  const double w = space.weights(std::span<const double>(&x, 1)).get(TacticalSituation::kOursAttack, GoalId::kPossession);
  EXPECT_FALSE(std::signbit(w));
}

TEST(ParameterSpace, RefusesBadBounds) {
  const auto make = [](double lower, double upper) {
    return ParameterSpace(Weights::defaults(), {TacticalSituation::kOursAttack}, {GoalId::kPossession}, lower, upper);
  };
  EXPECT_THROW(make(1, 0.5), std::invalid_argument);
  EXPECT_THROW(make(0.5, 0.5), std::invalid_argument);
  EXPECT_THROW(make(-0.1, 1), std::invalid_argument);
  EXPECT_THROW(make(0, std::nan("")), std::invalid_argument);
  try {
    make(1, 0.5);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inverted bounds"), std::string::npos) << e.what();
  }
}

TEST(ParameterSpace, RefusesAnAnchorOnlySelection) {
  // one goal of a scale-free row is its anchor: nothing left to tune
  Weights start = Weights::defaults();
  for (int g = 0; g < kGoalCount; ++g) start.set(TacticalSituation::kOursAttack, static_cast<GoalId>(g), 0);
  start.set(TacticalSituation::kOursAttack, GoalId::kShotChance, 1);
  EXPECT_THROW(ParameterSpace(start, {TacticalSituation::kOursAttack}, {GoalId::kShotChance}, 0, 1), std::invalid_argument);
}

TEST(ParameterNames, UnknownNamesListTheValidOnes) {
  try {
    parse_situations({"ours_attack", "penalty"}, "--situations");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--situations: unknown situation 'penalty'"), std::string::npos) << what;
    EXPECT_NE(what.find("loose_midfield"), std::string::npos) << what;
  }
  try {
    parse_goals({"beauty"}, "--goals");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown goal function 'beauty'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(parse_goals({"maintain", "possession", "maintain"}, "g"),
            (std::vector<GoalId>{GoalId::kPossession, GoalId::kMaintain}));
}

// The point of the power of two: the scaled start is the same team, bit for bit.
TEST(ParameterSpace, ScaledStartPlaysTheSameMatch) {
  // the rows the team plays in most, made large (whatever the default values): the space
  // scales them down by 1/8 or more
  Weights start = Weights::defaults();
  for (const auto& [situation, factor] : {std::pair{TacticalSituation::kOursMidfield, 7.0},
                                         std::pair{TacticalSituation::kLooseMidfield, 9.0}}) {
    for (int g = 0; g < kGoalCount; ++g) {
      start.set(situation, static_cast<GoalId>(g), factor * start.get(situation, static_cast<GoalId>(g)));
    }
  }
  const ParameterSpace space(start, all_situations(), all_goals(), 0, 1);
  int scaled_down = 0;
  for (const Anchor& anchor : space.anchors()) scaled_down += anchor.exponent <= -3 ? 1 : 0;
  ASSERT_GE(scaled_down, 2);
  simcore::MatchConfig config;
  config.referee.half_seconds = 15;
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  const simcore::MatchResult original = simcore::Match(config, 5, agent::TeamSpec{"tuned", true, start, nullptr}, chaser).run();
  const simcore::MatchResult scaled = simcore::Match(config, 5, agent::TeamSpec{"tuned", true, space.base(), nullptr}, chaser).run();
  EXPECT_EQ(original.hash, scaled.hash);
  EXPECT_EQ(original.score, scaled.score);
}

}  // namespace
}  // namespace teamtune::tuner
