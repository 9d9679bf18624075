// The match record the replay viewer plays (docs/FILE-FORMATS.md, "Match record").
#include <nlohmann/json.hpp>

#include "base/files.h"
#include "reports/replay.h"
#include "tests/fuzz/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return teamtune::fuzz::parse_or_refuse(data, size, [](std::string_view text) {
    teamtune::reports::check_match_record(teamtune::base::parse_json_text(text, "fuzz"), "fuzz");
  });
}
