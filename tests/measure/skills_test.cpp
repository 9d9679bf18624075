// The agent's world model and skills measured against simulator truth (measure/skills_lab.h),
// held to their targets: the figures of docs/AGENT.md. Slow: full matches and many scenes.
#include <gtest/gtest.h>

#include "measure/skills_lab.h"

namespace teamtune::measure {
namespace {

double percent(int part, int whole) { return 100.0 * part / whole; }

TEST(AgentAgainstTruthTest, LocalisationOverFullMatchesAndItDependsOnlyOnPercepts) {
  const LocalisationReport clean = localisation(1.0, 1, 300);
  const LocalisationReport harsh = localisation(10.0, 1, 300);
  ASSERT_GT(clean.samples, 10000);
  EXPECT_TRUE(kLocalisationTarget.met(clean.rms_error)) << clean.rms_error;
  EXPECT_TRUE(kHarshLocalisationTarget.met(harsh.rms_error)) << harsh.rms_error;
  // an agent that read the simulator would not care about vision noise
  EXPECT_GT(harsh.rms_error, 3.0 * clean.rms_error);
  EXPECT_NEAR(clean.estimated_noise, 1.0, 0.2);
  EXPECT_NEAR(harsh.estimated_noise, 10.0, 2.0);
}

TEST(AgentAgainstTruthTest, BallVelocityAndPrediction) {
  const BallTrackingReport ball = ball_tracking(1.0, 1, 300);
  ASSERT_GT(ball.velocity_samples, 1000);
  ASSERT_GT(ball.prediction_samples, 1000);
  EXPECT_TRUE(kBallVelocityTarget.met(ball.velocity_rms_error)) << ball.velocity_rms_error;
  EXPECT_TRUE(kBallPredictionTarget.met(ball.prediction_median_error)) << ball.prediction_median_error;
}

TEST(AgentAgainstTruthTest, KickToStillAndRollingBalls) {
  const KickToReport still = kick_to(30, false, 1);
  EXPECT_TRUE(kStillKickToTarget.met(percent(still.on_target, still.trials))) << still.on_target << " of 30";
  const KickToReport rolling = kick_to(30, true, 2);
  EXPECT_TRUE(kRollingKickToTarget.met(percent(rolling.on_target, rolling.trials))) << rolling.on_target << " of 30";
  EXPECT_GT(still.mean_time_to_kick, 0);
}

TEST(AgentAgainstTruthTest, InterceptAPassingBall) {
  const InterceptReport caught = intercept(50, 3);
  EXPECT_TRUE(kInterceptTarget.met(percent(caught.intercepted, caught.trials))) << caught.intercepted << " of 50";
}

}  // namespace
}  // namespace teamtune::measure
