// The fit of the shot-quality model (measure/shot_fit.h): its pairing plan, its matches
// played in chunks by whatever plays them, the fit on one set of shots and the log loss
// and calibration on another.
#include "measure/shot_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "base/random.h"

namespace teamtune::measure {
namespace {

TEST(ShotFit, PairingsAreTeamPairsAndABadItemIsRefusedByFlag) {
  const std::vector<Pairing> pairings = parse_pairings("mrb:chaser,simple:simple");
  ASSERT_EQ(pairings.size(), 2U);
  EXPECT_EQ(pairings[0].first.name, "mrb");
  EXPECT_EQ(pairings[0].second.name, "chaser");
  EXPECT_EQ(pairings[1].second.name, "simple");
  try {
    parse_pairings("mrb:chaser,mrb");
    FAIL() << "an item without a colon passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--pairings = mrb: must be TEAM:TEAM");
  }
  EXPECT_THROW(parse_pairings(""), std::invalid_argument);
  EXPECT_THROW(parse_pairings("mrb:nobody"), std::invalid_argument);
}

TEST(ShotFit, EachSeedIsPlayedWithEachTeamOnTheLeft) {
  const std::vector<FitMatch> matches = pairing_matches(parse_pairings("mrb:chaser,simple:idle"), 3, 10, "fitting");
  ASSERT_EQ(matches.size(), 6U);
  EXPECT_EQ(matches[0].seed, 10U);
  EXPECT_EQ(matches[0].left.name, "mrb");
  EXPECT_EQ(matches[1].seed, 10U);
  EXPECT_EQ(matches[1].left.name, "chaser");
  EXPECT_EQ(matches[1].right.name, "mrb");
  EXPECT_EQ(matches[2].seed, 11U);
  EXPECT_EQ(matches[2].left.name, "mrb");
  EXPECT_EQ(matches[3].seed, 10U) << "every pairing from the first seed";
  EXPECT_EQ(matches[3].left.name, "simple");
  EXPECT_EQ(matches[4].label, "fitting match 5 (seed 10, idle vs simple)");
}

nlohmann::json attempt(bool goal) {
  return {{"team", "left"},   {"unum", 9},        {"time", 1.0},       {"distance", 8.0}, {"angle", 0.7},
          {"goalie_gap", 2.0}, {"blockers", 0},   {"elevation", 10.0}, {"on_target", true}, {"goal", goal}};
}

TEST(ShotFit, MatchesArePlayedInChunksAndTheirAttemptsCollected) {
  const std::vector<FitMatch> matches = pairing_matches(parse_pairings("mrb:chaser"), 90, 1, "fitting");
  std::vector<std::size_t> chunks;
  const MatchPlayer play = [&chunks](std::span<const FitMatch> some) {
    chunks.push_back(some.size());
    std::vector<nlohmann::json> stats;
    for (const FitMatch& match : some) {
      // a goal in every match of an odd seed, a miss besides in every match
      nlohmann::json attempts = nlohmann::json::array({attempt(false)});
      if (match.seed % 2 == 1) attempts.push_back(attempt(true));
      stats.push_back({{"attempts", attempts}});
    }
    return stats;
  };
  std::vector<int> told;
  const Shots shots = play_shots(matches, play, [&told](const Shots& so_far, std::size_t of) {
    EXPECT_EQ(of, 90U);
    told.push_back(so_far.matches);
  });
  EXPECT_EQ(chunks, (std::vector<std::size_t>{kShotsChunk, kShotsChunk, 90 - 2 * kShotsChunk}));
  EXPECT_EQ(told, (std::vector<int>{40, 80, 90}));
  EXPECT_EQ(shots.matches, 90);
  // seeds 1..45, each twice: 23 odd seeds
  EXPECT_EQ(shots.goals(), 46);
  EXPECT_EQ(shots.attempts.size(), 90U + 46U);

  const MatchPlayer broken = [](std::span<const FitMatch> some) {
    const nlohmann::json damaged{{"attempts", nlohmann::json::array({nlohmann::json{{"team", "middle"}}})}};
    return std::vector<nlohmann::json>(some.size(), damaged);
  };
  try {
    play_shots(matches, broken, nullptr);
    FAIL() << "a damaged attempt passed";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fitting match 1 (seed 1, mrb vs chaser): ", 0), 0U) << e.what();
  }
}

TEST(ShotFit, LogLossOfCertainAndOfEvenPredictions) {
  const LogLosses even = log_losses({0.5, 0.5}, {1, 0}, 0.5);
  EXPECT_DOUBLE_EQ(even.model, std::log(2.0));
  EXPECT_DOUBLE_EQ(even.base_rate, std::log(2.0));
  const LogLosses sure = log_losses({1.0, 0.0}, {1, 0}, 0.25);
  EXPECT_LT(sure.model, 1e-11) << "clamped, not log(0)";
  EXPECT_DOUBLE_EQ(sure.base_rate, -(std::log(0.25) + std::log(0.75)) / 2);
}

Shots drawn_shots(std::uint64_t seed, int count) {
  base::Random random(seed);
  Shots shots;
  shots.matches = count / 10;
  for (int i = 0; i < count; ++i) {
    simcore::ShotAttempt shot;
    shot.distance = random.uniform(2, 30);
    shot.angle = random.uniform(0.1, 1.5);
    shot.goalie_gap = random.uniform(0, 12);
    shot.blockers = static_cast<int>(random.uniform(0, 3));
    shot.elevation = random.uniform(0, 50);
    shot.on_target = random.uniform(0, 1) < 0.5;
    // close shots on target score
    shot.goal = random.uniform(0, 1) < (shot.on_target ? 1.0 : 0.2) * 4 / (4 + shot.distance);
    shots.attempts.push_back(shot);
  }
  return shots;
}

TEST(ShotFit, TheModelFittedOnSomeShotsBeatsTheBaseRateOnOthers) {
  const Shots fitting = drawn_shots(1, 4000);
  const Shots held_out = drawn_shots(2, 2000);
  const ShotFit fit = fit_shot_model(fitting, held_out, "drawn");
  EXPECT_EQ(fit.model.shots, 4000);
  EXPECT_EQ(fit.model.goals, fitting.goals());
  EXPECT_EQ(fit.model.fitted_on, "drawn");
  EXPECT_LT(fit.held_out.model, fit.held_out.base_rate);
  ASSERT_EQ(fit.calibration.size(), 10U);
  int binned = 0;
  for (const CalibrationBin& bin : fit.calibration) binned += bin.shots;
  EXPECT_EQ(binned, 2000) << "every held-out shot, in a bin";
  EXPECT_THROW(fit_shot_model(Shots{}, held_out, "none"), std::invalid_argument);
}

}  // namespace
}  // namespace teamtune::measure
