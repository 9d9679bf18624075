#include "agent/kick_policy.h"

#include <array>
#include <stdexcept>
#include <vector>

#include "base/field_error.h"
#include "base/files.h"
#include "base/json_fields.h"

namespace teamtune::agent {

extern const char* const kKickPolicyJson;

namespace {

// The file's members as plain data: the network is rebuilt from them once they are read.
struct KickPolicyNode {
  std::vector<double> position;
  double error = 0;
  std::array<double, kKickActionCount> mean{};
  std::array<double, kKickActionCount> log_sigma{};
  double value = 0;
};

struct KickPolicyFields {
  nlohmann::json training = nlohmann::json::object();
  gng::GrowingNeuralGasConfig gng;
  std::int64_t signals = 0;
  std::vector<KickPolicyNode> nodes;
  std::vector<std::array<int, 3>> edges;  // node a, node b, age
};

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
        f.section(
            "gng",
            [&] {
              f.field("winner_rate", d.gng.winner_rate, base::Bounds{0, 1});
              f.field("neighbour_rate", d.gng.neighbour_rate, base::Bounds{0, 1});
              f.field("insertion_interval", d.gng.insertion_interval, base::Bounds{1, 1e9});
              f.field("max_edge_age", d.gng.max_edge_age, base::Bounds{1, 1e9});
              f.field("insertion_error_factor", d.gng.insertion_error_factor, base::Bounds{0, 1});
              f.field("error_decay", d.gng.error_decay, base::Bounds{0, 1});
              f.field("max_nodes", d.gng.max_nodes, base::Bounds{2, 100000});
              f.field("width_factor", d.gng.width_factor, base::Bounds{1e-6, 1e6});
            },
            base::kRequired);
        f.field("signals", d.signals);
        f.items(
            "nodes", d.nodes,
            [&](auto& node) {
              f.field("position", node.position, base::kRequired);
              f.field("error", node.error);
              f.field("mean", node.mean, base::kRequired);
              f.field("log_sigma", node.log_sigma, base::kRequired);
              f.field("value", node.value);
            },
            base::kRequired);
        f.field("edges", d.edges, base::kRequired);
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
  const gng::GrowingNeuralGas& network = policy.network;
  KickPolicyFields d{policy.training, network.config(), network.signals(), {}, {}};
  for (int i = 0; i < network.size(); ++i) {
    const std::span<const double> position = network.position(i);
    const std::span<const double> outputs = network.outputs(i);
    KickPolicyNode node{std::vector<double>(position.begin(), position.end()), network.error(i), {}, {}, 0};
    for (int a = 0; a < kKickActionCount; ++a) {
      node.mean[a] = outputs[a];
      node.log_sigma[a] = outputs[kKickActionCount + a];
    }
    node.value = outputs[2 * kKickActionCount];
    d.nodes.push_back(node);
  }
  for (const gng::GrowingNeuralGas::Edge& edge : network.edges()) d.edges.push_back({edge.a, edge.b, edge.age});
  return base::write_document(d);
}

KickPolicy kick_policy_from_json(const nlohmann::json& document, const std::string& source) {
  const KickPolicyFields d = base::read_document<KickPolicyFields>(document, source);
  std::vector<double> positions;
  std::vector<double> errors;
  std::vector<double> outputs;
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    const KickPolicyNode& node = d.nodes[i];
    if (node.position.size() != static_cast<std::size_t>(kKickFeatureCount)) {
      throw base::field_error(source, "network.nodes[" + std::to_string(i) + "].position",
                              base::shown_json(nlohmann::json(node.position)),
                              "must be an array of " + std::to_string(kKickFeatureCount) + " numbers (the kick features)");
    }
    positions.insert(positions.end(), node.position.begin(), node.position.end());
    errors.push_back(node.error);
    outputs.insert(outputs.end(), node.mean.begin(), node.mean.end());
    outputs.insert(outputs.end(), node.log_sigma.begin(), node.log_sigma.end());
    outputs.push_back(node.value);
  }
  std::vector<gng::GrowingNeuralGas::Edge> edges;
  for (const auto& [a, b, age] : d.edges) edges.push_back({a, b, age});
  gng::GrowingNeuralGasConfig gng = d.gng;
  gng.dimension = kKickFeatureCount;
  gng.outputs = kKickPolicyOutputs;
  try {
    return KickPolicy{gng::GrowingNeuralGas(gng, std::move(positions), std::move(errors), std::move(outputs),
                                             std::move(edges), d.signals),
                      d.training};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": network: " + e.what());
  }
}

KickPolicy read_kick_policy_file(const std::string& path) {
  return kick_policy_from_json(base::read_json_file(path, "the kick policy file"), path);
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
