// The approach policy file: versioned JSON (docs/FILE-FORMATS.md, "Approach policy").
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "learning/approach_learning.h"

namespace teamtune::learning {

inline constexpr const char* kPolicyFormat = "teamtune-approach-policy";
inline constexpr int kPolicyVersion = 1;

nlohmann::json policy_to_json(const ApproachPolicy& policy);
// Throws std::invalid_argument "<source>: <key> = <value>: <reason>" for a document that
// is not a policy of a known version or whose fields are inconsistent.
ApproachPolicy policy_from_json(const nlohmann::json& document, const std::string& source);

// Written to `path`.tmp and renamed, so a reader never sees half a file.
void write_policy_file(const std::string& path, const ApproachPolicy& policy);
ApproachPolicy read_policy_file(const std::string& path);

}  // namespace teamtune::learning
