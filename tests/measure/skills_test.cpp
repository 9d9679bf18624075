// The agent's world model and skills measured against simulator truth (app/skills_lab):
// the figures of docs/AGENT.md. Slow: full matches and many scenes.
#include <gtest/gtest.h>

#include "measure/skills_lab.h"

namespace teamtune::measure {
namespace {

TEST(AgentAgainstTruthTest, LocalisationOverFullMatchesAndItDependsOnlyOnPercepts) {
  const LocalisationReport clean = localisation(1.0, 1, 300);
  const LocalisationReport harsh = localisation(10.0, 1, 300);
  ASSERT_GT(clean.samples, 10000);
  EXPECT_LE(clean.rms_error, 0.05);
  EXPECT_LE(harsh.rms_error, 0.5);
  // an agent that read the simulator would not care about vision noise
  EXPECT_GT(harsh.rms_error, 3.0 * clean.rms_error);
  EXPECT_NEAR(clean.estimated_noise, 1.0, 0.2);
  EXPECT_NEAR(harsh.estimated_noise, 10.0, 2.0);
}

TEST(AgentAgainstTruthTest, BallVelocityAndPrediction) {
  const BallTrackingReport ball = ball_tracking(1.0, 1, 300);
  ASSERT_GT(ball.velocity_samples, 1000);
  ASSERT_GT(ball.prediction_samples, 1000);
  EXPECT_LE(ball.velocity_rms_error, 0.3);
  EXPECT_LE(ball.prediction_median_error, 0.5);
}

TEST(AgentAgainstTruthTest, KickToStillAndRollingBalls) {
  const KickToReport still = kick_to(30, false, 1);
  EXPECT_GE(still.on_target, 24) << "80 % of 30";
  const KickToReport rolling = kick_to(30, true, 2);
  EXPECT_GE(rolling.on_target, 18) << "60 % of 30";
  EXPECT_GT(still.mean_time_to_kick, 0);
}

TEST(AgentAgainstTruthTest, InterceptAPassingBall) {
  const InterceptReport caught = intercept(50, 3);
  EXPECT_GE(caught.intercepted, 45) << "90 % of 50";
}

}  // namespace
}  // namespace teamtune::measure
