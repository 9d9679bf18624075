// A search benchmark with a known answer (docs/TUNING.md, "The search benchmark"): an
// executor whose "matches" are draws of a noisy test function of the tuned point, so the
// real search, racing and database path runs in seconds against a known optimum.
//
// A match of the tuned team with point x on seed s (and opponent, side) reports, as the
// tuned team's expected goals, f(x) + noise with the noise made of two parts, as real
// matches have them: one that the seed alone decides (common to every point, so paired
// comparisons cancel it) and one that any change of x redraws (matches are chaotic in the
// weights). Use it with the objective `xg`.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "execution/match_executor.h"
#include "tuner/parameters.h"

namespace teamtune::tuner {

struct NoisyFunction {
  enum class Shape {
    kSphere,     // f = top - scale * |x - optimum|^2 / n
    kEllipsoid,  // the same along the axes of a fixed random rotation, curvatures 1 .. condition
  };
  Shape shape = Shape::kSphere;
  std::vector<double> optimum;  // in the units of x; its dimension is the space's
  double top = 0;               // f(optimum)
  double scale = 1;             // f falls by scale over a mean squared distance of 1
  double condition = 100;       // kEllipsoid: the largest curvature over the smallest
  double noise = 1;             // sd of one match's value around f(x)
  double seed_share = 0.5;      // the share of its variance the seed alone decides
  std::uint64_t seed = 1;       // the rotation's

  double value(std::span<const double> x) const;  // f(x), without noise

 private:
  mutable std::vector<std::vector<double>> rotation_;  // built at first use, from seed
  mutable std::vector<double> curvature_;
};

class FunctionExecutor final : public execution::MatchExecutor {
 public:
  FunctionExecutor(const ParameterSpace& space, NoisyFunction function)
      : space_(space), function_(std::move(function)) {}

  std::vector<execution::MatchOutcome> play(const simcore::MatchConfig& config, std::span<const execution::MatchTask> tasks) override;
  int parallelism() const override { return 1; }

  const NoisyFunction& function() const { return function_; }
  long matches_played() const { return played_; }

 private:
  double draw(const execution::MatchTask& task, bool tuned_left, std::span<const double> x) const;

  const ParameterSpace& space_;
  NoisyFunction function_;
  long played_ = 0;
};

}  // namespace teamtune::tuner
