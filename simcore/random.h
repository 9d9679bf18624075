// Owned, seeded random streams (docs/DETERMINISM.md).
//
// Every random number in a match comes from a Random owned by that match, seeded by
// derive_seed(match seed, purpose) so that each purpose (referee, one agent's
// effectors, one agent's vision, ...) has its own independent stream. The engine is
// std::mt19937_64, whose output sequence the C++ standard fixes. The standard library's
// distributions are not the same everywhere, so uniform() is written here and normal()
// is Boost's ziggurat, whose algorithm and tables are fixed by the Boost version.
#pragma once

#include <cstdint>
#include <random>

namespace teamtune::simcore {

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

 private:
  std::mt19937_64 engine_;
};

// The purposes of a match's streams; an agent's stream adds its player index.
enum class StreamPurpose : std::uint64_t {
  kReferee = 1,
  kFieldAndBall = 2,
  kEffectors = 0x100,  // + player index
  kVision = 0x200,     // + player index
  kPhysicsEngine = 0x300,
};

inline std::uint64_t stream_seed(std::uint64_t match_seed, StreamPurpose purpose, int index = 0) {
  return derive_seed(match_seed, static_cast<std::uint64_t>(purpose) + static_cast<std::uint64_t>(index));
}

}  // namespace teamtune::simcore
