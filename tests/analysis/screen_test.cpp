// Morris' elementary effects (analysis/screen.h): effects that recover a known linear
// function exactly and show a spread for an interaction, failed points skipped.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/screen.h"

namespace teamtune::analysis {
namespace {

using tuner::MorrisDesign;
using tuner::morris_design;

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

}  // namespace
}  // namespace teamtune::analysis
