// The physics floor of a match, for `teamtune bench` (docs/PERFORMANCE.md): the bodies and
// static geometry of a match, every player pushed by a random force each step, and no
// agents, referee or vision — what a match costs at the least.
#pragma once

#include <cstdint>

#include "simcore/match_config.h"

namespace teamtune::simcore {

struct PhysicsFloor {
  long steps = 0;           // physics steps taken
  double wall_seconds = 0;  // s they took (the set-up not counted)
};

// `seconds` of simulated time on the field of `seed`, players at random spots.
PhysicsFloor physics_floor(const MatchConfig& config, double seconds, std::uint64_t seed);

}  // namespace teamtune::simcore
