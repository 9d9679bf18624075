#include "tuner/morris.h"

#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "base/random.h"
#include "tuner/run_flags.h"

namespace teamtune::tuner {

namespace {

constexpr std::uint64_t kDesignStream = 0x5c4ee9;  // the stream of the design's draws

int below(base::Random& random, int n) { return static_cast<int>(random.next() % static_cast<std::uint64_t>(n)); }

}  // namespace

MorrisDesign morris_design(int dimension, int trajectories, int levels, std::uint64_t seed) {
  if (dimension < 1) throw std::invalid_argument("a screen needs at least one weight to vary");
  if (trajectories > 1000) {
    throw std::invalid_argument(std::string(kTrajectoriesFlag) + " " + std::to_string(trajectories) + ": at most 1000");
  }
  if (trajectories < 2) {
    throw std::invalid_argument(std::string(kTrajectoriesFlag) + " " + std::to_string(trajectories) + ": needs at least 2 (a spread)");
  }
  if (levels < 2 || levels % 2 != 0) {
    throw std::invalid_argument(std::string(kLevelsFlag) + " " + std::to_string(levels) + ": must be even and at least 2");
  }
  MorrisDesign design;
  design.dimension = dimension;
  design.trajectories = trajectories;
  design.levels = levels;
  design.delta = static_cast<double>(levels) / (2.0 * (levels - 1));
  base::Random random(base::derive_seed(seed, kDesignStream));
  const int half = levels / 2;  // levels from which a step of delta up (or down) stays inside
  const auto at = [levels](const std::vector<int>& level) {
    std::vector<double> x;
    for (const int l : level) x.push_back(static_cast<double>(l) / (levels - 1));
    return x;
  };
  for (int t = 0; t < trajectories; ++t) {
    std::vector<int> direction(static_cast<std::size_t>(dimension));
    std::vector<int> level(static_cast<std::size_t>(dimension));
    for (int i = 0; i < dimension; ++i) {
      const bool up = random.next() % 2 == 0;
      direction[static_cast<std::size_t>(i)] = up ? 1 : -1;
      // up: from levels 0 .. p/2 - 1; down: from p/2 .. p - 1; a step is p/2 levels
      level[static_cast<std::size_t>(i)] = below(random, half) + (up ? 0 : half);
    }
    std::vector<int> order(static_cast<std::size_t>(dimension));
    std::iota(order.begin(), order.end(), 0);
    for (int i = dimension - 1; i > 0; --i) {
      std::swap(order[static_cast<std::size_t>(i)], order[static_cast<std::size_t>(below(random, i + 1))]);
    }
    design.points.push_back(at(level));
    design.steps.push_back({-1, 0});
    for (const int i : order) {
      const int d = direction[static_cast<std::size_t>(i)];
      level[static_cast<std::size_t>(i)] += d * half;
      design.points.push_back(at(level));
      design.steps.push_back({i, d});
    }
  }
  return design;
}

}  // namespace teamtune::tuner
