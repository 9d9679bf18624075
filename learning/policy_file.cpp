#include "learning/policy_file.h"

#include <nlohmann/json.hpp>

#include "agent/kick_policy.h"
#include "base/files.h"
#include "base/json_fields.h"
#include "gng/stored_network.h"

namespace teamtune::learning {
namespace {

// The file's members as plain data: the network is rebuilt from them once they are read.
struct PolicyFields {
  std::uint64_t seed = 0;
  int episodes = 0;
  std::string database_run;
  ApproachTaskConfig task;
  ApproachLearnerConfig learner;
  gng::StoredNetwork network;
};

// A node's outputs: the one action's mean and log sigma, the critic's value (ReinforceGng's
// layout for one action).
constexpr gng::OutputGroup kOutputs[] = {{"mean", 1, true, base::kOptional},
                                         {"log_sigma", 1, true, base::kOptional},
                                         {"value", 1, true, base::kOptional}};

template <class Fields, class Document>
void bind_policy(Fields& f, Document& d) {
  f.constant("format", std::string(kPolicyFormat), std::string("must be \"") + kPolicyFormat + "\"");
  f.constant("version", kPolicyVersion, "this teamtune reads version " + std::to_string(kPolicyVersion));
  f.section(
      "training",
      [&] {
        f.field("seed", d.seed);
        f.field("episodes", d.episodes);
        if (Fields::kReading || !d.database_run.empty()) f.field("database_run", d.database_run);
      },
      base::kRequired);
  f.section("task", [&] { bind_fields(f, d.task); }, base::kRequired);
  f.section("learner", [&] { bind_fields(f, d.learner); }, base::kRequired);
  f.section("network", [&] { gng::bind_state(f, d.network, kOutputs); }, base::kRequired);
}

void bind_fields(base::JsonReader& fields, PolicyFields& document) { bind_policy(fields, document); }
void bind_fields(base::JsonWriter& fields, const PolicyFields& document) { bind_policy(fields, document); }

}  // namespace

nlohmann::json policy_to_json(const ApproachPolicy& policy) {
  return base::write_document(PolicyFields{policy.seed, policy.episodes, policy.database_run, policy.task,
                                           policy.learner, gng::stored_network(policy.network.network())});
}

ApproachPolicy policy_from_json(const nlohmann::json& document, const std::string& source) {
  const PolicyFields d = base::read_document<PolicyFields>(document, source);
  d.task.check(source, "task.");
  d.learner.check(source, "learner.");
  gng::GrowingNeuralGasConfig gng = d.learner.reinforce.gng;
  gng.outputs = ReinforceGng::kOutputs;
  return ApproachPolicy{d.task,
                        d.learner,
                        ReinforceGng(d.learner.reinforce, gng::restored_network(gng, d.network, source)),
                        d.seed,
                        d.episodes,
                        d.database_run};
}

void write_policy_file(const std::string& path, const ApproachPolicy& policy) {
  base::write_file_atomically(path, policy_to_json(policy).dump() + '\n');
}

ApproachPolicy read_policy_file(const std::string& path) {
  return policy_from_json(base::read_json_file(path, "the policy file", agent::kMaxPolicyFileBytes), path);
}

}  // namespace teamtune::learning
