#include "learning/policy_file.h"

#include <array>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "base/field_error.h"
#include "base/files.h"
#include "base/json_fields.h"

namespace teamtune::learning {
namespace {

// The file's members as plain data: the network is rebuilt from them once they are read.
struct PolicyNode {
  std::vector<double> position;
  double error = 0;
  double mean = 0;
  double log_sigma = 0;
  double value = 0;
};

struct PolicyFields {
  std::uint64_t seed = 0;
  int episodes = 0;
  std::string database_run;
  ApproachTaskConfig task;
  ApproachLearnerConfig learner;
  std::int64_t signals = 0;
  std::vector<PolicyNode> nodes;
  std::vector<std::array<int, 3>> edges;  // node a, node b, age
};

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
  f.section(
      "network",
      [&] {
        f.field("signals", d.signals);
        f.items(
            "nodes", d.nodes,
            [&](auto& node) {
              f.field("position", node.position, base::kRequired);
              f.field("error", node.error);
              f.field("mean", node.mean);
              f.field("log_sigma", node.log_sigma);
              f.field("value", node.value);
            },
            base::kRequired);
        f.field("edges", d.edges, base::kRequired);
      },
      base::kRequired);
}

void bind_fields(base::JsonReader& fields, PolicyFields& document) { bind_policy(fields, document); }
void bind_fields(base::JsonWriter& fields, const PolicyFields& document) { bind_policy(fields, document); }

}  // namespace

nlohmann::json policy_to_json(const ApproachPolicy& policy) {
  const gng::GrowingNeuralGas& network = policy.network.network();
  PolicyFields d{policy.seed, policy.episodes, policy.database_run, policy.task, policy.learner, network.signals(), {}, {}};
  for (int i = 0; i < network.size(); ++i) {
    const std::span<const double> position = network.position(i);
    const std::span<const double> outputs = network.outputs(i);
    d.nodes.push_back({std::vector<double>(position.begin(), position.end()), network.error(i),
                       outputs[ReinforceGng::kMean], outputs[ReinforceGng::kLogSigma], outputs[ReinforceGng::kValue]});
  }
  for (const gng::GrowingNeuralGas::Edge& edge : network.edges()) d.edges.push_back({edge.a, edge.b, edge.age});
  return base::write_document(d);
}

ApproachPolicy policy_from_json(const nlohmann::json& document, const std::string& source) {
  const PolicyFields d = base::read_document<PolicyFields>(document, source);
  d.task.check(source, "task.");
  d.learner.check(source, "learner.");

  const auto dimension = static_cast<std::size_t>(d.learner.reinforce.gng.dimension);
  std::vector<double> positions;
  std::vector<double> errors;
  std::vector<double> outputs;
  for (std::size_t i = 0; i < d.nodes.size(); ++i) {
    const PolicyNode& node = d.nodes[i];
    if (node.position.size() != dimension) {
      throw base::field_error(source, "network.nodes[" + std::to_string(i) + "].position",
                              base::shown_json(nlohmann::json(node.position)),
                              "must be an array of " + std::to_string(dimension) + " numbers");
    }
    positions.insert(positions.end(), node.position.begin(), node.position.end());
    errors.push_back(node.error);
    outputs.insert(outputs.end(), {node.mean, node.log_sigma, node.value});
  }
  std::vector<gng::GrowingNeuralGas::Edge> edge_list;
  for (const auto& [a, b, age] : d.edges) edge_list.push_back({a, b, age});
  gng::GrowingNeuralGasConfig gng = d.learner.reinforce.gng;
  gng.outputs = ReinforceGng::kOutputs;
  try {
    gng::GrowingNeuralGas restored(gng, std::move(positions), std::move(errors), std::move(outputs), std::move(edge_list),
                              d.signals);
    return ApproachPolicy{d.task, d.learner, ReinforceGng(d.learner.reinforce, std::move(restored)), d.seed,
                          d.episodes, d.database_run};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": network: " + e.what());
  }
}

void write_policy_file(const std::string& path, const ApproachPolicy& policy) {
  base::write_file_atomically(path, policy_to_json(policy).dump() + '\n');
}

ApproachPolicy read_policy_file(const std::string& path) {
  return policy_from_json(base::read_json_file(path, "the policy file"), path);
}

}  // namespace teamtune::learning
