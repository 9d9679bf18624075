// The weights file (docs/FILE-FORMATS.md, "Weights file").
#include <nlohmann/json.hpp>

#include "base/files.h"
#include "evaluator/weights.h"
#include "tests/fuzz/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return teamtune::fuzz::parse_or_refuse(data, size, [](std::string_view text) {
    teamtune::evaluator::Weights::from_json(teamtune::base::parse_json_text(text, "fuzz"), "fuzz");
  });
}
