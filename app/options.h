// Options several subcommands share: the match config with its command-line overrides,
// and the strict reading of seeds.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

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

}  // namespace teamtune::app
