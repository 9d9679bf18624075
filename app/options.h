// Options several subcommands share: the match config with its command-line overrides.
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

}  // namespace teamtune::app
