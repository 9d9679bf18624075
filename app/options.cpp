#include "app/options.h"

#include <charconv>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <system_error>

#include "base/text.h"

namespace teamtune::app {

void MatchConfigOptions::add_to(CLI::App& sub) {
  sub.add_option("--config", config_path, "Match config JSON overriding the defaults (docs/FILE-FORMATS.md)");
  sub.add_option("--half-seconds", half_seconds, "Length of each half in seconds of game time (default 300)");
  sub.add_option("--noise", noise, "Vision noise multiplier: 0 exact, 1 default, 10 harsh");
}

simcore::MatchConfig MatchConfigOptions::load() const {
  simcore::MatchConfig config = config_path.empty() ? simcore::MatchConfig{} : simcore::MatchConfig::from_file(config_path);
  // flags go through the same checks as the file, naming the flag in errors
  auto apply = [&config](const char* flag, const char* section, const char* key, double value) {
    nlohmann::json overrides = config.to_json();
    overrides[section][key] = value;
    config = simcore::MatchConfig::from_json(overrides, flag);
  };
  if (half_seconds) apply("--half-seconds", "referee", "half_seconds", *half_seconds);
  if (noise) apply("--noise", "vision", "noise", *noise);
  return config;
}

const CLI::Validator kSeed(
    [](std::string& text) -> std::string {
      std::uint64_t value = 0;
      const char* end = text.data() + text.size();
      const auto [stop, error] = std::from_chars(text.data(), end, value);
      if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) {
        return "'" + base::shortened(text, 40) + "' is not a seed: decimal digits only, 0 to 2^64 - 1";
      }
      if (error != std::errc() || stop != end) {
        return base::shortened(text, 40) + " does not fit in 64 bits (at most 2^64 - 1)";
      }
      return "";
    },
    "SEED");

std::string count_refusal(std::string_view text, const CountBound& bound) {
  const std::string shown = base::shortened(std::string(text), 40);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos) {
    return "'" + shown + "' is not a count: decimal digits only";
  }
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || stop != end || value > static_cast<std::uint64_t>(bound.most)) {
    return shown + ": must be at most " + std::to_string(bound.most) + " (" + bound.why + ")";
  }
  if (value < static_cast<std::uint64_t>(bound.least)) return shown + ": must be at least " + std::to_string(bound.least);
  return "";
}

CLI::Option* bounded(CLI::Option* option, const CountBound& bound) {
  option->check(CLI::Validator([bound](std::string& text) { return count_refusal(text, bound); }, "", "count"));
  option->description(option->get_description() + " (at most " + std::to_string(bound.most) + ": " + bound.why + ")");
  return option;
}

}  // namespace teamtune::app
