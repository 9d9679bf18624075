// Owned, seeded random streams (docs/DETERMINISM.md).
//
// Every random number teamtune draws comes from a Random owned by a match, a learning
// run or a tuning run, seeded by derive_seed(seed, purpose) so that each purpose (the
// referee, one agent's effectors, one agent's vision, a learner's exploration, ...) has
// its own independent stream. The engine is std::mt19937_64, whose output sequence the
// C++ standard fixes. The standard library's distributions are not the same everywhere,
// so uniform() is written here and normal() is Boost's ziggurat, whose algorithm and
// tables are fixed by the Boost version.
#pragma once

#include <cstdint>
#include <random>

namespace teamtune::base {

// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// The seed of stream `purpose` of a match or run seeded with `seed`.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t purpose) {
  return mix64(mix64(seed) ^ mix64(purpose + 0x632be59bd9b4e019ULL));
}

class Random {
 public:
  explicit Random(std::uint64_t seed = 0) : engine_(seed) {}

  std::uint64_t next() { return engine_(); }
  // uniform in [0, 1), 53 random bits
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  bool bernoulli(double p) { return uniform() < p; }
  // standard normal: boost::random::normal_distribution, the ziggurat of Marsaglia and
  // Tsang with 128 layers, one engine draw per variate nearly always. A match draws
  // millions of variates for the vision noise; with the polar method (a log, a square
  // root, a division and a rejection loop per pair) an mrb match took 3.8 % longer.
  double normal();
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

  // The whole state is the engine's (Boost's normal_distribution keeps none between
  // variates), so equal streams draw equal numbers from here on.
  bool operator==(const Random& other) const = default;

 private:
  std::mt19937_64 engine_;
};

}  // namespace teamtune::base
