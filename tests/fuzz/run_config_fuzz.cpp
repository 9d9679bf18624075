// The run config a trial database stores (docs/FILE-FORMATS.md, "Run config"): read back
// on every resume, and damaged databases hold anything.
#include <nlohmann/json.hpp>

#include "base/files.h"
#include "tests/fuzz/fuzz.h"
#include "tuner/run_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return teamtune::fuzz::parse_or_refuse(data, size, [](std::string_view text) {
    teamtune::tuner::RunConfig::from_json(teamtune::base::parse_json_text(text, "fuzz"), "fuzz");
  });
}
