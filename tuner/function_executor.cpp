#include "tuner/function_executor.h"

#include <bit>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "base/random.h"
#include "simcore/match_result.h"
#include "tuner/objective.h"

namespace teamtune::tuner {
namespace {

// an orthonormal basis by Gram-Schmidt on normal draws: a fixed random rotation
std::vector<std::vector<double>> random_rotation(std::size_t n, std::uint64_t seed) {
  base::Random random(base::derive_seed(seed, 0x70747));
  std::vector<std::vector<double>> basis;
  while (basis.size() < n) {
    std::vector<double> v(n);
    for (double& e : v) e = random.normal();
    for (const std::vector<double>& b : basis) {
      double dot = 0;
      for (std::size_t i = 0; i < n; ++i) dot += v[i] * b[i];
      for (std::size_t i = 0; i < n; ++i) v[i] -= dot * b[i];
    }
    double norm = 0;
    for (const double e : v) norm += e * e;
    norm = std::sqrt(norm);
    if (norm < 1e-9) continue;
    for (double& e : v) e /= norm;
    basis.push_back(std::move(v));
  }
  return basis;
}

}  // namespace

double NoisyFunction::value(std::span<const double> x) const {
  const std::size_t n = optimum.size();
  if (x.size() != n) throw std::invalid_argument("noisy function: a point of another dimension");
  double loss = 0;
  if (shape == Shape::kSphere) {
    for (std::size_t i = 0; i < n; ++i) loss += (x[i] - optimum[i]) * (x[i] - optimum[i]);
  } else {
    if (rotation_.empty()) {
      rotation_ = random_rotation(n, seed);
      for (std::size_t i = 0; i < n; ++i) {
        curvature_.push_back(n > 1 ? std::pow(condition, static_cast<double>(i) / static_cast<double>(n - 1)) : 1.0);
      }
      // mean curvature 1: the same scale means the same fall over the box as the sphere
      double mean = 0;
      for (const double c : curvature_) mean += c / static_cast<double>(n);
      for (double& c : curvature_) c /= mean;
    }
    for (std::size_t k = 0; k < n; ++k) {
      double along = 0;
      for (std::size_t i = 0; i < n; ++i) along += rotation_[k][i] * (x[i] - optimum[i]);
      loss += curvature_[k] * along * along;
    }
  }
  return top - scale * loss / static_cast<double>(n);
}

// the noise: a part from the seed, opponent and side alone, and a part that also depends
// on every bit of x
double FunctionExecutor::draw(const execution::MatchTask& task, bool tuned_left, std::span<const double> x) const {
  const std::uint64_t match = base::derive_seed(task.seed, tuned_left ? 1 : 2);
  base::Random common(match);
  std::uint64_t key = match;
  for (const double e : x) key = base::mix64(key ^ std::bit_cast<std::uint64_t>(e + 0.0));
  base::Random own(key);
  const double sd = function_.noise;
  return function_.value(x) + sd * std::sqrt(function_.seed_share) * common.normal() +
         sd * std::sqrt(1 - function_.seed_share) * own.normal();
}

std::vector<execution::MatchOutcome> FunctionExecutor::play(const simcore::MatchConfig&, std::span<const execution::MatchTask> tasks) {
  std::vector<execution::MatchOutcome> outcomes;
  outcomes.reserve(tasks.size());
  for (const execution::MatchTask& task : tasks) {
    const bool tuned_left = task.left.name == kTunedTeam;
    const std::vector<double> x = space_.point(tuned_left ? task.left.weights : task.right.weights);
    const double value = draw(task, tuned_left, x);
    execution::PlayedMatch match;
    match.stats.possession = {0.5, 0.5};
    match.stats.expected_goals = tuned_left ? std::array<double, 2>{value, 0} : std::array<double, 2>{0, value};
    match.stats_json = simcore::stats_summary_json(match.stats).dump();
    std::uint64_t hash = task.seed;
    for (const double e : x) hash = base::mix64(hash ^ std::bit_cast<std::uint64_t>(e));
    match.hash = hash;
    ++played_;
    outcomes.push_back({match, {}});
  }
  return outcomes;
}

}  // namespace teamtune::tuner
