// Morris' design (tuner/morris.h): the trajectories' shape, the design's determinism,
// bad sizes; and a screen's run config.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "tuner/run_config.h"
#include "tuner/morris.h"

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
