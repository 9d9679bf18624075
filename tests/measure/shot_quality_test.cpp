// The shot-quality model (measure/shot_quality.h): the fit recovers known coefficients,
// the calibration table bins by decile, and a real match's stored attempts give back the
// expected goals its statistics carry.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "agent/team.h"
#include "base/random.h"
#include "measure/play_match.h"
#include "measure/shot_quality.h"
#include "simcore/match_config.h"

namespace teamtune::measure {
namespace {

TEST(ShotQuality, TheFitRecoversTheCoefficientsShotsWereDrawnWith) {
  const ShotFeatures truth{2.0, -1.5, 0.8, 0.3, -1.0, 1.2, -0.5};
  base::Random random(11);
  std::vector<ShotFeatures> features;
  std::vector<int> goals;
  for (int i = 0; i < 20000; ++i) {
    simcore::ShotAttempt shot;
    shot.distance = random.uniform(2, 30);
    shot.angle = random.uniform(0.1, 1.5);
    shot.goalie_gap = random.uniform(0, 12);
    shot.blockers = static_cast<int>(random.uniform(0, 3));
    shot.on_target = random.uniform(0, 1) < 0.5;
    shot.elevation = random.uniform(0, 50);
    const ShotFeatures x = shot_features(shot);
    double z = 0;
    for (int j = 0; j < kShotFeatureCount; ++j) z += truth[static_cast<std::size_t>(j)] * x[static_cast<std::size_t>(j)];
    features.push_back(x);
    goals.push_back(random.uniform(0, 1) < 1 / (1 + std::exp(-z)) ? 1 : 0);
  }
  const ShotFeatures fitted = fit_logistic(features, goals);
  for (int j = 0; j < kShotFeatureCount; ++j) {
    EXPECT_NEAR(fitted[static_cast<std::size_t>(j)], truth[static_cast<std::size_t>(j)], 0.2) << shot_feature_names()[static_cast<std::size_t>(j)];
  }
  EXPECT_THROW(fit_logistic({}, {}), std::invalid_argument);
}

TEST(ShotQuality, CalibrationBinsAreDecilesOfThePrediction) {
  std::vector<double> predicted;
  std::vector<int> goals;
  for (int i = 0; i < 100; ++i) {
    predicted.push_back(i / 100.0);
    goals.push_back(i >= 90 ? 1 : 0);
  }
  const std::vector<CalibrationBin> bins = calibration(predicted, goals, 10);
  ASSERT_EQ(bins.size(), 10u);
  for (const CalibrationBin& bin : bins) EXPECT_EQ(bin.shots, 10);
  EXPECT_NEAR(bins[0].predicted, 0.045, 1e-12);
  EXPECT_DOUBLE_EQ(bins[0].actual, 0);
  EXPECT_DOUBLE_EQ(bins[9].actual, 1);
  EXPECT_DOUBLE_EQ(bins[9].low, 0.90);
  EXPECT_DOUBLE_EQ(bins[9].high, 0.99);
}

TEST(ShotQuality, TheStandardModelPrefersCloseOpenShotsOnTarget) {
  const ShotQualityModel& model = ShotQualityModel::standard();
  ASSERT_GT(model.shots, 0) << "the compiled-in model is fitted";
  simcore::ShotAttempt close;
  close.distance = 6;
  close.angle = 1.0;
  close.goalie_gap = 3;
  close.on_target = true;
  simcore::ShotAttempt far = close;
  far.distance = 25;
  far.angle = 0.28;
  simcore::ShotAttempt blocked = close;
  blocked.blockers = 2;
  simcore::ShotAttempt wide = close;
  wide.on_target = false;
  EXPECT_GT(model.probability(close), model.probability(far));
  EXPECT_GT(model.probability(close), model.probability(blocked));
  EXPECT_GT(model.probability(close), model.probability(wide));
}

TEST(ShotQuality, AMatchsStoredAttemptsGiveBackItsExpectedGoals) {
  simcore::MatchConfig config;
  config.referee.half_seconds = 60;
  const MatchOutput match =
      play_match(config, 5, agent::parse_team_spec("mrb"), agent::parse_team_spec("chaser"));
  const nlohmann::json stats = match.result.to_json()["stats"];
  const std::vector<simcore::ShotAttempt> attempts = shot_attempts_from_stats(stats, "match");
  ASSERT_FALSE(attempts.empty()) << "mrb shoots against chaser within 2 minutes";
  double left = 0, right = 0;
  int left_attempts = 0;
  for (const simcore::ShotAttempt& shot : attempts) {
    (shot.team == simcore::Side::kLeft ? left : right) += ShotQualityModel::standard().probability(shot);
    left_attempts += shot.team == simcore::Side::kLeft ? 1 : 0;
  }
  EXPECT_EQ(stats["left"]["shot_attempts"].get<int>(), left_attempts);
  // the stored features are rounded to the millimetre: the sums agree closely, not exactly
  EXPECT_NEAR(stats["left"]["expected_goals"].get<double>(), left, 1e-2);
  EXPECT_NEAR(stats["right"]["expected_goals"].get<double>(), right, 1e-2);
  EXPECT_GT(left, 0);
  EXPECT_THROW(shot_attempts_from_stats(nlohmann::json{{"attempts", {{{"team", "up"}}}}}, "bad"), std::invalid_argument);
}

}  // namespace
}  // namespace teamtune::measure
