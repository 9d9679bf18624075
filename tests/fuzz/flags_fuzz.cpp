// The flag parsers and the text helpers every message and table goes through: durations
// (--max-time, --match-timeout), objectives (--objective), hashes, seeds, counts
// (--matches, --episodes, ...), sweep axes (--weight), and the terminal text and width of
// any bytes.
#include <string>

#include "app/options.h"
#include "base/text.h"
#include "process/duration.h"
#include "tests/fuzz/fuzz.h"
#include "tuner/sweep_axes.h"
#include "tuner/terms.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return teamtune::fuzz::parse_or_refuse(data, size, [](std::string_view text) {
    const auto refused = [](auto parse) {
      try {
        parse();
      } catch (const std::invalid_argument&) {
      }
    };
    refused([&] { teamtune::process::parse_duration(text, "--max-time"); });
    refused([&] { teamtune::tuner::Objective::parse(text, "--objective"); });
    refused([&] { teamtune::base::parse_hash_hex(text, "state_hash"); });
    std::string seed(text);
    (void)teamtune::app::kSeed(seed);  // an error text, or "" for a seed
    (void)teamtune::app::count_refusal(text, teamtune::app::kMatchCount);
    refused([&] { teamtune::tuner::parse_sweep_axis(text, "--weight"); });
    const std::string shown = teamtune::base::terminal_text(text);
    if (!teamtune::base::is_plain_text(shown)) throw std::logic_error("terminal_text left a control character");
    (void)teamtune::base::display_width(shown);
    (void)teamtune::base::shortened(text, 10);
  });
}
