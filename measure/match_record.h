// The match record as a file (docs/FILE-FORMATS.md, "Match record"): the recorder's
// frames and events with a header naming the seed, the teams, the pitch, the config and
// the situations and team actions the decision layer's codes stand for.
#pragma once

#include <nlohmann/json.hpp>

#include "simcore/match.h"

namespace teamtune::measure {

// The record of a match played with RecordOptions::record; `result` is its result.
nlohmann::json match_record(const simcore::Match& match, const simcore::MatchResult& result);

}  // namespace teamtune::measure
