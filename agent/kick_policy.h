// A trained kick approach (docs/FILE-FORMATS.md, "Kick policy"; docs/LEARNING.md, "The
// learned kick"): an extended Growing Neural Gas whose nodes carry the Gaussian actor's
// means and log sigmas and the critic's value, as `teamtune learn kick` trained it. A
// player plays its greedy action, the mean mu(x) = sum phi_i(x) m_i.
//
// The file is read here, below learning/, so that agents can play it; learning/ writes it
// and keeps how it was trained ("training") as its own JSON, which this reader keeps as
// written.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "agent/kick_approach.h"
#include "gng/growing_neural_gas.h"

namespace teamtune::agent {

inline constexpr const char* kKickPolicyFormat = "teamtune-kick-policy";
inline constexpr int kKickPolicyVersion = 3;
// Node outputs: the means, the log sigmas, the value (ReinforceGng's layout).
inline constexpr int kKickPolicyOutputs = 2 * kKickActionCount + 1;
// The largest policy file read (kick and approach policies): a network at its bound of
// 100 000 nodes is some 40 MB of JSON. A larger file is refused before it is read, not
// after a document of it has been built (1 M nodes: 1.2 GB).
inline constexpr std::uintmax_t kMaxPolicyFileBytes = std::uintmax_t{64} << 20;

struct KickPolicy {
  gng::GrowingNeuralGas network;  // dimension kKickFeatureCount, kKickPolicyOutputs per node
  nlohmann::json training;         // how it was trained: an object, as learning/ wrote it

  KickAction mean_action(const KickFeatures& features) const;
};

nlohmann::json kick_policy_to_json(const KickPolicy& policy);
// Throws std::invalid_argument "<source>: <key> = <value>: <reason>" for a document that is
// not a kick policy of a known version, or whose network is inconsistent or not finite.
KickPolicy kick_policy_from_json(const nlohmann::json& document, const std::string& source);
KickPolicy read_kick_policy_file(const std::string& path);
// Written to `path`.tmp and renamed, so a reader never sees half a file.
void write_kick_policy_file(const std::string& path, const KickPolicy& policy);

// The policy the team `mrb-learned` plays, compiled in from agent/data/kick_policy.json
// (docs/LEARNING.md, "The learned kick in matches"); read once.
std::shared_ptr<const KickPolicy> builtin_kick_policy();

// Plays a policy's mean action; the policy is shared by every player of a team (it does
// not change while it plays).
class PolicyKickApproach final : public KickApproach {
 public:
  explicit PolicyKickApproach(std::shared_ptr<const KickPolicy> policy) : policy_(std::move(policy)) {}
  KickAction act(const KickFeatures& features, const WorldModel& /*world*/) override {
    return policy_->mean_action(features);
  }
  std::unique_ptr<KickApproach> clone() const override { return std::make_unique<PolicyKickApproach>(*this); }

 private:
  std::shared_ptr<const KickPolicy> policy_;
};

}  // namespace teamtune::agent
