// Options several subcommands share: the match config with its command-line overrides,
// and the strict reading of seeds.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "simcore/match_config.h"

namespace teamtune::app {

struct MatchConfigOptions {
  std::string config_path;                // --config
  std::optional<double> half_seconds;     // --half-seconds
  std::optional<double> noise;            // --noise

  void add_to(CLI::App& sub);
  // The config file (or the defaults) with the flags applied; throws std::invalid_argument.
  simcore::MatchConfig load() const;
};

// A seed as typed: decimal digits only, at most 2^64 - 1. Without it CLI11 reads "-1" as
// 2^64 - 1 and "" as 0, and two values too large for 64 bits as the same seed.
extern const CLI::Validator kSeed;

// The bounds of the count options (matches, episodes, points): far beyond any real run,
// and low enough that what a count makes (a plan of matches, a vector of episodes, a
// grid of points) fits in memory and its products fit in an int.
struct CountBound {
  std::int64_t least;
  std::int64_t most;
  const char* why;  // said in --help and in the error
};
inline constexpr CountBound kMatchCount{1, 100000, "the matches are planned and kept in memory at once"};
inline constexpr CountBound kValidationMatchCount{0, 100000, "the matches are planned and kept in memory at once"};
inline constexpr CountBound kEpisodeCount{1, 1000000, "every episode is kept in memory for the curve and the database"};
inline constexpr CountBound kTrajectoryCount{2, 1000, "the design's points are made before the first is played"};
inline constexpr CountBound kLevelCount{2, 100, "grid levels of each weight"};
inline constexpr CountBound kTrialCount{1, 10000000, "a resumed run reads every trial back"};
inline constexpr CountBound kBlockCount{1, 1000, "race blocks multiply the matches of a trial"};
inline constexpr CountBound kPopulationCount{1, 10000, "a generation is played as one batch"};
inline constexpr CountBound kRowCount{1, 1000000, "rows of a table"};
// Checks `option`'s text against `bound` as it is typed, before CLI11 converts it (read as
// 64 bits: a value past an int is refused by the bound, never wrapped), so before
// anything is allocated or created, and says the bound and its reason in --help.
// Errors read "--matches: 2147483647: must be at most 100000 (the reason)".
CLI::Option* bounded(CLI::Option* option, const CountBound& bound);
// What bounded() says of `text`: "" for a count within `bound`, else why not.
std::string count_refusal(std::string_view text, const CountBound& bound);

}  // namespace teamtune::app
