// The approach policy (docs/FILE-FORMATS.md, "Approach policy") and the learner's config
// (docs/LEARNING.md), whose sections the policy file holds.
#include <nlohmann/json.hpp>

#include "base/files.h"
#include "learning/approach_learning.h"
#include "learning/policy_file.h"
#include "tests/fuzz/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return teamtune::fuzz::parse_or_refuse(data, size, [](std::string_view text) {
    const nlohmann::json document = teamtune::base::parse_json_text(text, "fuzz");
    try {
      teamtune::learning::policy_from_json(document, "fuzz");
    } catch (const std::invalid_argument&) {
    }
    if (document.is_object()) teamtune::learning::ApproachLearnerConfig::from_json(document, "fuzz");
  });
}
