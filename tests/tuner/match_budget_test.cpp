// --max-matches as a run spends it (tuner/match_budget.h): the final race's reserve is
// kept from trials and training blocks, and only the final race may use it.
#include "tuner/match_budget.h"

#include <gtest/gtest.h>

namespace teamtune::tuner {
namespace {

TEST(MatchBudget, KeepsTheFinalRacesReserveFromEverythingElse) {
  MatchBudget budget{100, 30, 60};
  EXPECT_TRUE(budget.fits(10));
  EXPECT_FALSE(budget.fits(11));  // 60 + 11 > 100 - 30
  EXPECT_TRUE(budget.fits(40, true));
  EXPECT_FALSE(budget.fits(41, true));
  budget.used = 100;
  EXPECT_TRUE(budget.fits(0, true));
  EXPECT_FALSE(budget.fits(1, true));
}

TEST(MatchBudget, WithoutALimitEverythingFits) {
  const MatchBudget budget{std::nullopt, 30, 1'000'000};
  EXPECT_TRUE(budget.fits(1'000'000));
  EXPECT_TRUE(budget.fits(1, true));
}

}  // namespace
}  // namespace teamtune::tuner
