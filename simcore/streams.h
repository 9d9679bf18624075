// The random streams of one match: one per purpose, each seeded from the match seed
// (docs/DETERMINISM.md), so that an agent's commands never shift another agent's noise.
#pragma once

#include <cstdint>

#include "base/random.h"

namespace teamtune::simcore {

using base::Random;

// The purposes of a match's streams; an agent's stream adds its player index.
enum class StreamPurpose : std::uint64_t {
  kReferee = 1,
  kFieldAndBall = 2,
  kEffectors = 0x100,  // + player index
  kVision = 0x200,     // + player index
  kPhysicsEngine = 0x300,
};

inline std::uint64_t stream_seed(std::uint64_t match_seed, StreamPurpose purpose, int index = 0) {
  return base::derive_seed(match_seed, static_cast<std::uint64_t>(purpose) + static_cast<std::uint64_t>(index));
}

}  // namespace teamtune::simcore
