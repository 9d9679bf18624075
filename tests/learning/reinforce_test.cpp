// REINFORCE (Williams 1992) on one-dimensional bandits: the eligibilities against finite
// differences, their expectation against the analytic gradient of the expected reward,
// and ReinforceGng's own update against both.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "learning/gaussian_policy.h"
#include "gng/growing_neural_gas.h"
#include "learning/reinforce_gng.h"
#include "base/random.h"

namespace teamtune::learning {
namespace {

// the bandit: r(a) = -(a - best)^2
constexpr double kBest = 0.5;
double reward(double action) { return -(action - kBest) * (action - kBest); }
// E[r] for a ~ N(mu, sigma): -((mu - best)^2 + sigma^2)
double expected_reward(double mean, double sigma) { return -((mean - kBest) * (mean - kBest) + sigma * sigma); }

double standard_normal_cdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

struct MeanAndError {
  double mean = 0;
  double standard_error = 0;
};

MeanAndError mean_of(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  double squares = 0;
  for (double v : values) squares += (v - mean) * (v - mean);
  const double variance = squares / static_cast<double>(values.size() - 1);
  return {mean, std::sqrt(variance / static_cast<double>(values.size()))};
}

TEST(ReinforceTest, EligibilitiesAreTheDerivativesOfTheLogDensity) {
  const double h = 1e-6;
  for (const double action : {-0.7, 0.1, 0.45, 1.3}) {
    for (const double mean : {-0.2, 0.3}) {
      for (const double sigma : {0.05, 0.4, 1.5}) {
        const GaussianEligibility e = gaussian_eligibility(action, mean, sigma);
        const double d_mean = (gaussian_log_density(action, mean + h, sigma) -
                               gaussian_log_density(action, mean - h, sigma)) / (2 * h);
        const double d_log_sigma = (gaussian_log_density(action, mean, sigma * std::exp(h)) -
                                    gaussian_log_density(action, mean, sigma * std::exp(-h))) / (2 * h);
        EXPECT_NEAR(e.mean, d_mean, 1e-6 * std::max(1.0, std::abs(d_mean)));
        EXPECT_NEAR(e.log_sigma, d_log_sigma, 1e-6 * std::max(1.0, std::abs(d_log_sigma)));
      }
    }
  }
}

TEST(ReinforceTest, CensoredEligibilitiesAreTheDerivativesOfTheLogTailProbability) {
  const double bound = 1.0;
  const double h = 1e-6;
  // tails through erfc, which keeps its digits far out
  auto log_upper = [bound](double mean, double sigma) {
    return std::log(0.5 * std::erfc((bound - mean) / sigma / std::numbers::sqrt2));
  };
  auto log_lower = [bound](double mean, double sigma) { return std::log(standard_normal_cdf((-bound - mean) / sigma)); };
  for (const double mean : {-0.8, 0.0, 0.6, 0.95}) {
    for (const double sigma : {0.1, 0.3, 1.0}) {
      const GaussianEligibility upper = censored_gaussian_eligibility(bound, mean, sigma, bound);
      EXPECT_NEAR(upper.mean, (log_upper(mean + h, sigma) - log_upper(mean - h, sigma)) / (2 * h), 1e-5 * (1 + std::abs(upper.mean)));
      EXPECT_NEAR(upper.log_sigma,
                  (log_upper(mean, sigma * std::exp(h)) - log_upper(mean, sigma * std::exp(-h))) / (2 * h),
                  1e-5 * (1 + std::abs(upper.log_sigma)));
      const GaussianEligibility lower = censored_gaussian_eligibility(-bound, mean, sigma, bound);
      EXPECT_NEAR(lower.mean, (log_lower(mean + h, sigma) - log_lower(mean - h, sigma)) / (2 * h), 1e-5 * (1 + std::abs(lower.mean)));
      EXPECT_NEAR(lower.log_sigma,
                  (log_lower(mean, sigma * std::exp(h)) - log_lower(mean, sigma * std::exp(-h))) / (2 * h),
                  1e-5 * (1 + std::abs(lower.log_sigma)));
    }
  }
  // inside the bounds: the plain Gaussian's
  const GaussianEligibility inside = censored_gaussian_eligibility(0.3, 0.1, 0.2, bound);
  const GaussianEligibility plain = gaussian_eligibility(0.3, 0.1, 0.2);
  EXPECT_EQ(inside.mean, plain.mean);
  EXPECT_EQ(inside.log_sigma, plain.log_sigma);
  // the asymptotic Mills ratio joins the exact one, and stays finite far out
  EXPECT_NEAR(inverse_mills_ratio(26.0 - 1e-9), inverse_mills_ratio(26.0 + 1e-9), 1e-8);  // slope ~1
  EXPECT_NEAR(inverse_mills_ratio(1000.0), 1000.001, 1e-6);
}

TEST(ReinforceTest, ExpectedRewardTimesEligibilityIsTheGradientOfTheExpectedReward) {
  const double mean = 0.2;
  const double sigma = 0.3;
  base::Random random(1992);
  std::vector<double> along_mean;
  std::vector<double> along_log_sigma;
  const double baseline = expected_reward(mean, sigma);  // any baseline independent of a
  for (int i = 0; i < 200000; ++i) {
    const double action = random.normal(mean, sigma);
    const GaussianEligibility e = gaussian_eligibility(action, mean, sigma);
    along_mean.push_back((reward(action) - baseline) * e.mean);
    along_log_sigma.push_back((reward(action) - baseline) * e.log_sigma);
  }
  // dJ/dmu = -2 (mu - best), dJ/d ln sigma = sigma dJ/dsigma = -2 sigma^2
  const MeanAndError g_mean = mean_of(along_mean);
  const MeanAndError g_log_sigma = mean_of(along_log_sigma);
  EXPECT_NEAR(g_mean.mean, -2 * (mean - kBest), 4 * g_mean.standard_error);
  EXPECT_NEAR(g_log_sigma.mean, -2 * sigma * sigma, 4 * g_log_sigma.standard_error);
  EXPECT_LT(g_mean.standard_error, 0.01);
}

// a ReinforceGng on one input whose state x = 0 sits on node 0 only (phi = (1, 0))
ReinforceGng bandit_learner(const ReinforceGngConfig& base, double mean, double sigma, double value) {
  ReinforceGngConfig config = base;
  config.gng.dimension = 1;
  config.gng.width_factor = 0.05;  // width 0.5 against a distance of 10
  config.adapt_network = false;
  gng::GrowingNeuralGasConfig gng = config.gng;
  gng.outputs = ReinforceGng::kOutputs;
  gng::GrowingNeuralGas network(gng, {0.0, 10.0}, {0.0, 0.0}, {mean, std::log(sigma), value, 0.0, 0.0, 0.0},
                           {{0, 1, 0}}, 0);
  return ReinforceGng(config, std::move(network));
}

double one_step_episode(ReinforceGng& learner, base::Random& random, const std::function<double(double)>& r) {
  const std::vector<double> x{0.0};
  learner.begin_episode(x);
  const double action = learner.sample_action(random);
  learner.learn(r(action), {});
  learner.end_episode();
  return action;
}

TEST(ReinforceTest, ReinforceGngMakesWilliamsUpdateWithTheTdErrorAsReinforcementMinusBaseline) {
  ReinforceGngConfig config;
  config.mean_rate = 0.1;
  config.sigma_rate = 0.05;
  config.critic_rate = 0.2;
  config.action_bound = 10;
  const double mean = 0.2;
  const double sigma = 0.3;
  const double value = -0.1;
  ReinforceGng learner = bandit_learner(config, mean, sigma, value);
  const std::vector<double> x{0.0};
  ASSERT_NEAR(learner.evaluate(x).mean, mean, 1e-15);
  base::Random random(5);
  const double action = one_step_episode(learner, random, reward);
  const double td_error = reward(action) - value;
  EXPECT_DOUBLE_EQ(learner.last_td_error(), td_error);
  const std::span<const double> w = learner.network().outputs(0);
  const GaussianEligibility e = gaussian_eligibility(action, mean, sigma);
  EXPECT_NEAR(w[ReinforceGng::kMean], mean + config.mean_rate * td_error * sigma * sigma * e.mean, 1e-15);
  EXPECT_NEAR(w[ReinforceGng::kLogSigma], std::log(sigma) + config.sigma_rate * td_error * e.log_sigma, 1e-15);
  EXPECT_NEAR(w[ReinforceGng::kValue], value + config.critic_rate * td_error, 1e-15);
  // node 1 has phi = e^-200 at x: practically unchanged
  EXPECT_NEAR(learner.network().outputs(1)[ReinforceGng::kMean], 0.0, 1e-80);
}

TEST(ReinforceTest, ReinforceGngsExpectedUpdateIsTheRewardGradient) {
  // tiny rates: the policy hardly moves, so the mean update estimates the gradient at (mu, sigma)
  ReinforceGngConfig config;
  config.mean_rate = 1e-7;
  config.sigma_rate = 1e-7;
  config.critic_rate = 0;
  config.action_bound = 10;
  const double mean = 0.2;
  const double sigma = 0.3;
  ReinforceGng learner = bandit_learner(config, mean, sigma, expected_reward(mean, sigma));
  base::Random random(7);
  std::vector<double> mean_steps;
  std::vector<double> log_sigma_steps;
  for (int i = 0; i < 200000; ++i) {
    const double before_mean = learner.network().outputs(0)[ReinforceGng::kMean];
    const double before_log_sigma = learner.network().outputs(0)[ReinforceGng::kLogSigma];
    one_step_episode(learner, random, reward);
    mean_steps.push_back((learner.network().outputs(0)[ReinforceGng::kMean] - before_mean) / config.mean_rate);
    log_sigma_steps.push_back((learner.network().outputs(0)[ReinforceGng::kLogSigma] - before_log_sigma) /
                              config.sigma_rate);
  }
  // Williams' step alpha sigma^2 for the mean: E[step] = sigma^2 dJ/dmu
  const MeanAndError step_mean = mean_of(mean_steps);
  const MeanAndError step_log_sigma = mean_of(log_sigma_steps);
  EXPECT_NEAR(step_mean.mean, sigma * sigma * -2 * (mean - kBest), 4 * step_mean.standard_error);
  EXPECT_NEAR(step_log_sigma.mean, -2 * sigma * sigma, 4 * step_log_sigma.standard_error);
}

TEST(ReinforceTest, ClippedActionsFollowTheGradientOfTheClippedPolicysExpectedReward) {
  // best action 1.2 beyond the bound 1: a third of the samples are clipped
  const double bound = 1.0;
  const double best = 1.2;
  auto clipped_reward = [best, bound](double a) {
    const double c = std::clamp(a, -bound, bound);
    return -(c - best) * (c - best);
  };
  // E[r(clip(a))] by Simpson's rule inside the bounds plus the two clipped tails
  auto expected = [&](double mean, double sigma) {
    const int n = 20000;
    const double step = 2 * bound / n;
    double inside = 0;
    for (int i = 0; i <= n; ++i) {
      const double a = -bound + i * step;
      const double weight = i == 0 || i == n ? 1 : (i % 2 == 1 ? 4 : 2);
      inside += weight * clipped_reward(a) * std::exp(gaussian_log_density(a, mean, sigma));
    }
    inside *= step / 3;
    return inside + clipped_reward(bound) * (1 - standard_normal_cdf((bound - mean) / sigma)) +
           clipped_reward(-bound) * standard_normal_cdf((-bound - mean) / sigma);
  };
  const double mean = 0.8;
  const double sigma = 0.4;
  const double h = 1e-4;
  const double d_mean = (expected(mean + h, sigma) - expected(mean - h, sigma)) / (2 * h);
  const double d_log_sigma = (expected(mean, sigma * std::exp(h)) - expected(mean, sigma * std::exp(-h))) / (2 * h);

  base::Random random(11);
  std::vector<double> along_mean;
  std::vector<double> along_log_sigma;
  const double baseline = expected(mean, sigma);
  for (int i = 0; i < 200000; ++i) {
    const double action = std::clamp(random.normal(mean, sigma), -bound, bound);
    const GaussianEligibility e = censored_gaussian_eligibility(action, mean, sigma, bound);
    along_mean.push_back((clipped_reward(action) - baseline) * e.mean);
    along_log_sigma.push_back((clipped_reward(action) - baseline) * e.log_sigma);
  }
  const MeanAndError g_mean = mean_of(along_mean);
  const MeanAndError g_log_sigma = mean_of(along_log_sigma);
  EXPECT_NEAR(g_mean.mean, d_mean, 4 * g_mean.standard_error);
  EXPECT_NEAR(g_log_sigma.mean, d_log_sigma, 4 * g_log_sigma.standard_error);
}

TEST(ReinforceTest, ReinforceGngSolvesTheBandit) {
  ReinforceGngConfig config;
  config.mean_rate = 0.5;
  config.sigma_rate = 0.2;
  config.critic_rate = 0.1;
  ReinforceGng learner = bandit_learner(config, -0.5, 0.5, 0.0);
  base::Random random(13);
  for (int i = 0; i < 5000; ++i) one_step_episode(learner, random, reward);
  const ReinforceGng::Output out = learner.evaluate(std::vector<double>{0.0});
  EXPECT_NEAR(out.mean, kBest, 0.05);
  EXPECT_LT(out.sigma, 0.15);
  EXPECT_GE(out.sigma, config.min_sigma);
  // the critic tracks E[r] = -sigma^2 at the optimum
  EXPECT_NEAR(out.value, expected_reward(out.mean, out.sigma), 0.05);
}

}  // namespace
}  // namespace teamtune::learning
