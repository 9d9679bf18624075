// A run's match plan: which seed, opponent and side each match of a pass plays, and the
// seeds a run's passes take (RunConfig's training_seeds, block_seeds, final_block_seeds
// and validation_seeds are defined in tuner/match_plan.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include "db/records.h"

namespace teamtune::tuner {

// Seeds are stored as SQLite's signed 64-bit integers: every seed of a run is below this.
inline constexpr std::uint64_t kSeedLimit = std::uint64_t{1} << 63;

// One match of a trial or validation: which seed, which opponent of the pool, and the
// side the tuned team plays on. Match i (from 0) uses seed i / (2 P), opponent
// (i / 2) mod P and the left side for even i: every seed is played against every
// opponent on both sides before the next seed starts.
struct MatchSlot {
  std::uint64_t seed = 0;
  int opponent = 0;
  db::Side side = db::Side::kLeft;
};
std::vector<MatchSlot> match_plan(const std::vector<std::uint64_t>& seeds, int opponents, int matches);

// Whether the seeds first_a..last_a and first_b..last_b (both ends included) meet.
bool seed_ranges_overlap(std::uint64_t first_a, std::uint64_t last_a, std::uint64_t first_b, std::uint64_t last_b);

}  // namespace teamtune::tuner
