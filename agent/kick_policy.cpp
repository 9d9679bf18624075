#include "agent/kick_policy.h"

#include <vector>

#include "base/files.h"
#include "base/json_fields.h"
#include "gng/stored_network.h"

namespace teamtune::agent {

extern const char* const kKickPolicyJson;

namespace {

// The file's members as plain data: the network is rebuilt from them once they are read.
struct KickPolicyFields {
  nlohmann::json training = nlohmann::json::object();
  gng::GrowingNeuralGasConfig gng;
  gng::StoredNetwork network;
};

// A node's outputs in ReinforceGng's layout: the actor's means, their log sigmas, the
// critic's value.
constexpr gng::OutputGroup kKickOutputs[] = {{"mean", kKickActionCount, false, base::kRequired},
                                             {"log_sigma", kKickActionCount, false, base::kRequired},
                                             {"value", 1, true, base::kOptional}};

template <class Fields, class Document>
void bind_kick_policy(Fields& f, Document& d) {
  f.constant("format", std::string(kKickPolicyFormat),
             std::string("must be \"") + kKickPolicyFormat + "\" (a policy of `teamtune learn kick`)");
  f.constant("version", kKickPolicyVersion, "this teamtune reads version " + std::to_string(kKickPolicyVersion));
  if constexpr (Fields::kReading) {
    const nlohmann::json* training = f.raw("training", base::kRequired);
    if (training != nullptr) {
      if (!training->is_object()) f.fail("training", "must be an object");
      d.training = *training;
    }
  } else {
    f.put("training", d.training);
  }
  f.section(
      "network",
      [&] {
        f.section("gng", [&] { gng::bind_settings(f, d.gng); }, base::kRequired);
        gng::bind_state(f, d.network, kKickOutputs);
      },
      base::kRequired);
}

void bind_fields(base::JsonReader& fields, KickPolicyFields& document) { bind_kick_policy(fields, document); }
void bind_fields(base::JsonWriter& fields, const KickPolicyFields& document) { bind_kick_policy(fields, document); }

}  // namespace

KickAction KickPolicy::mean_action(const KickFeatures& features) const {
  std::vector<double> phi;
  network.activations(features, phi);
  KickAction action{};
  for (int i = 0; i < network.size(); ++i) {
    const std::span<const double> w = network.outputs(i);
    for (int a = 0; a < kKickActionCount; ++a) action[a] += phi[i] * w[a];
  }
  return action;
}

nlohmann::json kick_policy_to_json(const KickPolicy& policy) {
  return base::write_document(
      KickPolicyFields{policy.training, policy.network.config(), gng::stored_network(policy.network)});
}

KickPolicy kick_policy_from_json(const nlohmann::json& document, const std::string& source) {
  const KickPolicyFields d = base::read_document<KickPolicyFields>(document, source);
  gng::GrowingNeuralGasConfig gng = d.gng;
  gng.dimension = kKickFeatureCount;
  gng.outputs = kKickPolicyOutputs;
  return KickPolicy{gng::restored_network(gng, d.network, source, " (the kick features)"), d.training};
}

KickPolicy read_kick_policy_file(const std::string& path) {
  return kick_policy_from_json(base::read_json_file(path, "the kick policy file", kMaxPolicyFileBytes), path);
}

void write_kick_policy_file(const std::string& path, const KickPolicy& policy) {
  base::write_file_atomically(path, kick_policy_to_json(policy).dump() + '\n');
}

std::shared_ptr<const KickPolicy> builtin_kick_policy() {
  static const std::shared_ptr<const KickPolicy> policy = std::make_shared<const KickPolicy>(
      kick_policy_from_json(nlohmann::json::parse(kKickPolicyJson), "agent/data/kick_policy.json"));
  return policy;
}

}  // namespace teamtune::agent
