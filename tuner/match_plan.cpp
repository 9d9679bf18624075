#include "tuner/match_plan.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "tuner/run_config.h"
#include "tuner/run_flags.h"

namespace teamtune::tuner {
namespace {

// The seeds one pass of the match plan takes: one per round of 2 x |opponents| matches.
int seeds_per_block(int matches, std::size_t opponents) {
  const int per_seed = 2 * static_cast<int>(std::max<std::size_t>(opponents, 1));
  return (matches + per_seed - 1) / per_seed;
}

std::vector<std::uint64_t> seed_range(std::uint64_t first, int count) {
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < count; ++i) seeds.push_back(first + static_cast<std::uint64_t>(i));
  return seeds;
}

}  // namespace

std::vector<MatchSlot> match_plan(const std::vector<std::uint64_t>& seeds, int opponents, int matches) {
  std::vector<MatchSlot> plan;
  const int per_seed = 2 * opponents;
  for (int i = 0; i < matches; ++i) {
    const auto round = static_cast<std::size_t>(i / per_seed);
    if (round >= seeds.size()) throw std::invalid_argument("match plan: not enough seeds for " + std::to_string(matches) + " matches");
    plan.push_back({seeds[round], (i / 2) % opponents, i % 2 == 0 ? db::Side::kLeft : db::Side::kRight});
  }
  return plan;
}

bool seed_ranges_overlap(std::uint64_t first_a, std::uint64_t last_a, std::uint64_t first_b, std::uint64_t last_b) {
  return first_a <= last_b && first_b <= last_a;
}

std::vector<std::uint64_t> RunConfig::training_seeds() const { return block_seeds(0); }

std::vector<std::uint64_t> RunConfig::block_seeds(int block) const {
  const int count = seeds_per_block(matches, opponents.size());
  return seed_range(first_seed + static_cast<std::uint64_t>(block) * static_cast<std::uint64_t>(count), count);
}

std::vector<std::uint64_t> RunConfig::final_block_seeds(int block) const {
  const int count = seeds_per_block(matches, opponents.size());
  const std::uint64_t first = race ? race->first_seed : RaceRules{}.first_seed;
  return seed_range(first + static_cast<std::uint64_t>(block) * static_cast<std::uint64_t>(count), count);
}

std::vector<std::uint64_t> RunConfig::validation_seeds(int count) const {
  const int per_seed = 2 * static_cast<int>(std::max<std::size_t>(opponents.size(), 1));
  const int rounds = (count + per_seed - 1) / per_seed;
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < rounds; ++i) seeds.push_back(validation_first_seed + static_cast<std::uint64_t>(i));
  const std::vector<std::uint64_t> training = training_seeds();
  if (!seeds.empty() && !training.empty() && seed_ranges_overlap(seeds.front(), seeds.back(), training.front(), training.back())) {
    throw std::invalid_argument("held-out seeds " + std::to_string(seeds.front()) + ".." + std::to_string(seeds.back()) +
                                " overlap the training seeds " + std::to_string(training.front()) + ".." +
                                std::to_string(training.back()) + " (choose another " + kValidationFirstSeedFlag + ")");
  }
  if (!seeds.empty() && seeds.back() >= kSeedLimit) throw std::invalid_argument("held-out seeds must be below 2^63");
  return seeds;
}

}  // namespace teamtune::tuner
