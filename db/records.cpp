#include "db/records.h"

#include <algorithm>
#include <array>
#include <bit>
#include <nlohmann/json.hpp>
#include <string>
#include <xxhash.h>

#include "base/field_error.h"

namespace teamtune::db {
namespace {

template <typename Enum, std::size_t N>
Enum parse_name(const std::array<std::string_view, N>& names, std::string_view text, std::string_view field) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == text) return static_cast<Enum>(i);
  }
  std::string expected;
  for (std::string_view name : names) expected += (expected.empty() ? "" : ", ") + std::string(name);
  throw base::field_error("", field, base::shown_json(nlohmann::json(std::string(text))), "must be one of " + expected);
}

// indexed by the enumerators' values
constexpr std::array<std::string_view, 4> kRunStatusNames{"running", "interrupted", "finished", "failed"};
constexpr std::array<std::string_view, 2> kTrialStatusNames{"ok", "failed"};
constexpr std::array<std::string_view, 2> kSideNames{"left", "right"};
constexpr std::array<std::string_view, 2> kPhaseNames{"train", "eval"};
constexpr std::array<std::string_view, 2> kBlockKindNames{"training", "final"};

}  // namespace

std::string_view to_string(RunStatus status) { return kRunStatusNames[static_cast<std::size_t>(status)]; }
std::string_view to_string(TrialStatus status) { return kTrialStatusNames[static_cast<std::size_t>(status)]; }
std::string_view to_string(Side side) { return kSideNames[static_cast<std::size_t>(side)]; }
std::string_view to_string(EpisodePhase phase) { return kPhaseNames[static_cast<std::size_t>(phase)]; }
std::string_view to_string(BlockKind kind) { return kBlockKindNames[static_cast<std::size_t>(kind)]; }

RunStatus parse_run_status(std::string_view text, std::string_view field) {
  return parse_name<RunStatus>(kRunStatusNames, text, field);
}
TrialStatus parse_trial_status(std::string_view text, std::string_view field) {
  return parse_name<TrialStatus>(kTrialStatusNames, text, field);
}
Side parse_side(std::string_view text, std::string_view field) { return parse_name<Side>(kSideNames, text, field); }
EpisodePhase parse_episode_phase(std::string_view text, std::string_view field) {
  return parse_name<EpisodePhase>(kPhaseNames, text, field);
}
BlockKind parse_block_kind(std::string_view text, std::string_view field) {
  return parse_name<BlockKind>(kBlockKindNames, text, field);
}

std::uint64_t params_hash(std::span<const TrialParam> params) {
  std::vector<const TrialParam*> sorted;
  sorted.reserve(params.size());
  for (const TrialParam& param : params) sorted.push_back(&param);
  std::sort(sorted.begin(), sorted.end(), [](const TrialParam* a, const TrialParam* b) {
    return a->situation != b->situation ? a->situation < b->situation : a->goal < b->goal;
  });
  std::string bytes;
  for (const TrialParam* param : sorted) {
    bytes += param->situation;
    bytes += '\0';
    bytes += param->goal;
    bytes += '\0';
    // + 0.0 turns -0.0 into 0.0, as SQLite stores it, so a stored trial hashes the same
    const auto bits = std::bit_cast<std::uint64_t>(param->value + 0.0);
    for (int shift = 0; shift < 64; shift += 8) bytes += static_cast<char>((bits >> shift) & 0xff);
  }
  return XXH3_64bits(bytes.data(), bytes.size());
}

}  // namespace teamtune::db
