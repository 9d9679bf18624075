// Morris' design and elementary effects (tuner/screen.h): the trajectories' shape, the
// design's determinism, effects that recover a known linear function exactly and show a
// spread for an interaction, failed points skipped; and a screen's run config.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tuner/run_config.h"
#include "tuner/screen.h"

namespace teamtune::tuner {
namespace {

TEST(MorrisDesign, EachTrajectoryMovesEveryCoordinateOnceByDeltaInsideTheCube) {
  const MorrisDesign design = morris_design(7, 5, 4, 11);
  ASSERT_EQ(design.points.size(), 5u * 8u);
  EXPECT_DOUBLE_EQ(design.delta, 4.0 / 6.0);
  std::set<std::vector<double>> starts;
  for (int t = 0; t < 5; ++t) {
    std::set<int> moved;
    starts.insert(design.points[static_cast<std::size_t>(t * 8)]);
    EXPECT_EQ(design.steps[static_cast<std::size_t>(t * 8)].coordinate, -1);
    for (int j = 1; j <= 7; ++j) {
      const std::size_t n = static_cast<std::size_t>(t * 8 + j);
      const MorrisStep& step = design.steps[n];
      moved.insert(step.coordinate);
      for (int i = 0; i < 7; ++i) {
        const double before = design.points[n - 1][static_cast<std::size_t>(i)];
        const double after = design.points[n][static_cast<std::size_t>(i)];
        EXPECT_GE(after, 0.0);
        EXPECT_LE(after, 1.0);
        // on the grid of 4 levels
        EXPECT_DOUBLE_EQ(after * 3, std::round(after * 3));
        if (i == step.coordinate) {
          EXPECT_NEAR(after - before, step.direction * design.delta, 1e-12);
        } else {
          EXPECT_EQ(after, before);
        }
      }
    }
    EXPECT_EQ(moved.size(), 7u) << "every coordinate once";
  }
  EXPECT_GT(starts.size(), 1u);
  // the same seed, the same design; another seed, another
  EXPECT_EQ(morris_design(7, 5, 4, 11).points, design.points);
  EXPECT_NE(morris_design(7, 5, 4, 12).points, design.points);
}

TEST(MorrisDesign, BadSizesAreRefusedNamingTheFlag) {
  EXPECT_THROW(morris_design(0, 5, 4, 1), std::invalid_argument);
  try {
    morris_design(3, 1, 4, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--trajectories 1"), std::string::npos) << e.what();
  }
  try {
    morris_design(3, 4, 5, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--levels 5: must be even"), std::string::npos) << e.what();
  }
}

TEST(ElementaryEffects, ALinearFunctionsCoefficientsComeBackWithNoSpread) {
  const MorrisDesign design = morris_design(5, 6, 4, 3);
  const double a[] = {2.0, -1.0, 0.0, 0.5, 3.0};
  std::vector<double> values;
  for (const auto& x : design.points) {
    double f = 0;
    for (int i = 0; i < 5; ++i) f += a[i] * x[static_cast<std::size_t>(i)];
    values.push_back(f);
  }
  const std::vector<ElementaryEffects> effects = elementary_effects(design, values);
  ASSERT_EQ(effects.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(effects[static_cast<std::size_t>(i)].effects, 6);
    EXPECT_NEAR(effects[static_cast<std::size_t>(i)].mu, a[i], 1e-9);
    EXPECT_NEAR(effects[static_cast<std::size_t>(i)].mu_star, std::abs(a[i]), 1e-9);
    EXPECT_NEAR(effects[static_cast<std::size_t>(i)].sigma, 0, 1e-9);
  }
}

TEST(ElementaryEffects, AnInteractionSpreadsTheEffectsAndAFailedPointGivesNone) {
  const MorrisDesign design = morris_design(3, 8, 4, 5);
  std::vector<double> values;
  for (const auto& x : design.points) values.push_back(x[0] * x[1] + 0.1 * x[2]);  // 0 and 1 interact
  std::vector<ElementaryEffects> effects = elementary_effects(design, values);
  EXPECT_GT(effects[0].sigma, 0.1);
  EXPECT_GT(effects[1].sigma, 0.1);
  EXPECT_NEAR(effects[2].sigma, 0, 1e-9);
  EXPECT_NEAR(effects[2].mu, 0.1, 1e-9);
  // a failed second point: its own step and the next one give no effect
  values[1] = std::nan("");
  effects = elementary_effects(design, values);
  int total = 0;
  for (const ElementaryEffects& e : effects) total += e.effects;
  EXPECT_EQ(total, 8 * 3 - 2);
  // a prefix (a screen still running): the first trajectory's 4 points, its 3 effects
  values[1] = 0;
  effects = elementary_effects(design, std::vector<double>(values.begin(), values.begin() + 4));
  total = 0;
  for (const ElementaryEffects& e : effects) total += e.effects;
  EXPECT_EQ(total, 3);
}

TEST(ScreenConfig, TheDesignsPointsLieInTheBoxAndTheConfigRoundTrips) {
  RunConfig config;
  config.opponents = RunConfig::default_opponents();
  config.algorithm = kScreenAlgorithm;
  config.situations = parse_situations({"ours_attack"}, "--situations");
  config.screen = ScreenSpec{3, 4};
  config.lower = 0.25;
  config.upper = 2;
  const int k = config.space().dimension();
  config.stopping.max_evals = 3 * (k + 1);
  config.check();
  const auto points = config.screen_points();
  ASSERT_EQ(points.size(), static_cast<std::size_t>(3 * (k + 1)));
  for (const auto& x : points) {
    for (const double v : x) {
      EXPECT_GE(v, 0.25);
      EXPECT_LE(v, 2.0);
    }
  }
  const RunConfig back = RunConfig::from_json(config.to_json(), "config");
  EXPECT_EQ(back.screen, config.screen);
  EXPECT_EQ(back.to_json(), config.to_json());
  EXPECT_FALSE(RunConfig{}.to_json().contains("screen")) << "a search's config has no screen member";
  config.stopping.max_evals = 3;
  EXPECT_THROW(config.check(), std::invalid_argument);
  config.stopping.max_evals = 3 * (k + 1);
  config.stopping.max_matches = 3 * (k + 1) * 16 - 1;
  try {
    config.check();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--max-matches"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace teamtune::tuner
