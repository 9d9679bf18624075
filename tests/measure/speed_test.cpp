// How fast matches play (measure/speed.h): every figure timed once per run, runs told as
// they end, and the learned kick's cost the median of the runs' ratios.
#include "measure/speed.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "base/statistics.h"

namespace teamtune::measure {
namespace {

TEST(SpeedTest, EveryFigureOncePerRun) {
  simcore::MatchConfig config;
  config.referee.half_seconds = 2;
  std::vector<int> told;
  const SpeedReport report = measure_speed(config, 3, [&told](int run) { told.push_back(run); });
  EXPECT_EQ(told, (std::vector<int>{1, 2, 3}));
  std::vector<std::string> names;
  for (const SpeedFigure& figure : report.figures) {
    names.push_back(figure.name);
    ASSERT_EQ(figure.wall.size(), 3U) << figure.name;
    for (const double wall : figure.wall) EXPECT_GT(wall, 0) << figure.name;
    EXPECT_EQ(figure.median_wall(), base::median(figure.wall)) << figure.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"chaser vs chaser match", "simple vs simple match", "mrb vs mrb match",
                                             "mrb-learned vs mrb-learned match", "physics only"}));
  EXPECT_GE(report.simulated_seconds, 2 * config.referee.half_seconds);
  std::vector<double> ratios;
  for (std::size_t run = 0; run < 3; ++run) ratios.push_back(report.figures[3].wall[run] / report.figures[2].wall[run]);
  EXPECT_EQ(report.learned_kick_cost, base::median(ratios));
}

}  // namespace
}  // namespace teamtune::measure
