// REINFORCE for a Gaussian unit (Williams 1992, "Simple statistical gradient-following
// algorithms for connectionist reinforcement learning", Machine Learning 8).
//
// An action a ~ N(mu, sigma) has the characteristic eligibilities
//   d ln N / d mu      = (a - mu) / sigma^2
//   d ln N / d ln sigma = ((a - mu)^2 - sigma^2) / sigma^2,
// and E[(r - b) d ln N / d theta] is the gradient of the expected reward E[r] for any
// baseline b that does not depend on a. Williams suggests the step size alpha sigma^2
// for the mean, which makes its step (r - b)(a - mu): the same size at every sigma.
#pragma once

#include <cmath>
#include <numbers>

namespace teamtune::learning {

inline double gaussian_log_density(double action, double mean, double sigma) {
  const double z = (action - mean) / sigma;
  return -0.5 * z * z - std::log(sigma) - 0.5 * std::log(2.0 * std::numbers::pi);
}

struct GaussianEligibility {
  double mean = 0;       // d ln N / d mu
  double log_sigma = 0;  // d ln N / d ln sigma
};

inline GaussianEligibility gaussian_eligibility(double action, double mean, double sigma) {
  const double deviation = action - mean;
  const double variance = sigma * sigma;
  return {deviation / variance, (deviation * deviation - variance) / variance};
}

// phi(z) / (1 - Phi(z)), the inverse Mills ratio of the standard normal, with
// 1 - Phi(z) = erfc(z / sqrt 2) / 2; beyond z = 26, before both underflow, its asymptotic
// series z + 1/z - 2/z^3 + 10/z^5 - 74/z^7 (next term < 2e-10 there).
inline double inverse_mills_ratio(double z) {
  if (z > 26.0) {
    const double u = 1.0 / (z * z);
    return z + (1.0 + u * (-2.0 + u * (10.0 - 74.0 * u))) / z;
  }
  const double density = std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
  return density / (0.5 * std::erfc(z / std::numbers::sqrt2));
}

// The eligibilities of the action the task actually applies when it clips a ~ N(mu, sigma)
// to [-bound, bound]: the Gaussian censored at the bounds. Inside, as above; a clipped
// action is the event a >= bound (or <= -bound), of probability 1 - Phi(z) with
// z = (bound - mu) / sigma, whose log has d/d mu = lambda(z) / sigma and
// d/d ln sigma = z lambda(z) (lambda: the inverse Mills ratio); mirrored at -bound.
// So noise beyond a bound never pushes the mean past it.
inline GaussianEligibility censored_gaussian_eligibility(double action, double mean, double sigma, double bound) {
  if (action >= bound) {
    const double z = (bound - mean) / sigma;
    const double lambda = inverse_mills_ratio(z);
    return {lambda / sigma, z * lambda};
  }
  if (action <= -bound) {
    const double z = (mean + bound) / sigma;
    const double lambda = inverse_mills_ratio(z);
    return {-lambda / sigma, z * lambda};
  }
  return gaussian_eligibility(action, mean, sigma);
}

}  // namespace teamtune::learning
