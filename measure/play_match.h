// A match as the teamtune tools play it (match, worker, tune, validate, reproduce, bench):
// from two team specs, with the oracle of the coordination metric watching, and with its
// record when one is asked for.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "agent/team.h"
#include "simcore/match.h"

namespace teamtune::measure {

struct MatchOutput {
  simcore::MatchResult result;
  std::optional<nlohmann::json> record;  // with RecordOptions::record
};

MatchOutput play_match(const simcore::MatchConfig& config, std::uint64_t seed, const agent::TeamSpec& left,
                       const agent::TeamSpec& right, const simcore::RecordOptions& options = {});

}  // namespace teamtune::measure
