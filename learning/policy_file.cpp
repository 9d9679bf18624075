#include "learning/policy_file.h"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "learning/json_fields.h"

namespace teamtune::learning {
namespace {

std::vector<double> read_numbers(const nlohmann::json& array, std::size_t count, const std::string& source,
                                 const std::string& key) {
  if (!array.is_array() || array.size() != count) {
    throw_field_error(source, key, describe_json(array), "must be an array of " + std::to_string(count) + " numbers");
  }
  std::vector<double> numbers;
  for (const nlohmann::json& value : array) {
    if (!value.is_number()) throw_field_error(source, key, describe_json(value), "must be a number");
    numbers.push_back(value.get<double>());
  }
  return numbers;
}

}  // namespace

nlohmann::json policy_to_json(const ApproachPolicy& policy) {
  const GrowingNeuralGas& network = policy.network.network();
  nlohmann::json nodes = nlohmann::json::array();
  for (int i = 0; i < network.size(); ++i) {
    const std::span<const double> position = network.position(i);
    const std::span<const double> outputs = network.outputs(i);
    nodes.push_back({{"position", std::vector<double>(position.begin(), position.end())},
                     {"error", network.error(i)},
                     {"mean", outputs[ReinforceGng::kMean]},
                     {"log_sigma", outputs[ReinforceGng::kLogSigma]},
                     {"value", outputs[ReinforceGng::kValue]}});
  }
  nlohmann::json edges = nlohmann::json::array();
  for (const GrowingNeuralGas::Edge& edge : network.edges()) edges.push_back({edge.a, edge.b, edge.age});
  nlohmann::json training{{"seed", policy.seed}, {"episodes", policy.episodes}};
  if (!policy.database_run.empty()) training["database_run"] = policy.database_run;
  return {{"format", kPolicyFormat},
          {"version", kPolicyVersion},
          {"training", training},
          {"task", policy.task.to_json()},
          {"learner", policy.learner.to_json()},
          {"network", {{"signals", network.signals()}, {"nodes", nodes}, {"edges", edges}}}};
}

ApproachPolicy policy_from_json(const nlohmann::json& document, const std::string& source) {
  JsonFields fields(document, source, "");
  std::string format;
  fields.read("format", format);
  if (format != kPolicyFormat) {
    throw_field_error(source, "format", describe_json(fields.required("format")),
                      std::string("must be \"") + kPolicyFormat + "\"");
  }
  int version = 0;
  fields.read("version", version);
  if (version < 1 || version > kPolicyVersion) {
    throw_field_error(source, "version", describe_json(fields.required("version")),
                      "this teamtune reads version " + std::to_string(kPolicyVersion));
  }
  std::uint64_t seed = 0;
  int episodes = 0;
  std::string database_run;
  {
    JsonFields training(fields.required("training"), source, "training.");
    training.read("seed", seed);
    training.read("episodes", episodes);
    training.read("database_run", database_run);
    training.reject_unknown();
  }
  const ApproachTaskConfig task = ApproachTaskConfig::from_json(fields.required("task"), source + " (task)");
  const ApproachLearnerConfig learner =
      ApproachLearnerConfig::from_json(fields.required("learner"), source + " (learner)");

  JsonFields network(fields.required("network"), source, "network.");
  std::int64_t signals = 0;
  network.read("signals", signals);
  const nlohmann::json& nodes = network.required("nodes");
  const nlohmann::json& edges = network.required("edges");
  network.reject_unknown();
  fields.reject_unknown();

  const auto dimension = static_cast<std::size_t>(learner.reinforce.gng.dimension);
  if (!nodes.is_array()) throw_field_error(source, "network.nodes", describe_json(nodes), "must be an array");
  std::vector<double> positions;
  std::vector<double> errors;
  std::vector<double> outputs;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string prefix = "network.nodes[" + std::to_string(i) + "].";
    JsonFields node(nodes[i], source, prefix);
    const std::vector<double> position = read_numbers(node.required("position"), dimension, source, prefix + "position");
    positions.insert(positions.end(), position.begin(), position.end());
    double error = 0;
    double output[ReinforceGng::kOutputs] = {};
    node.read("error", error);
    node.read("mean", output[ReinforceGng::kMean]);
    node.read("log_sigma", output[ReinforceGng::kLogSigma]);
    node.read("value", output[ReinforceGng::kValue]);
    node.reject_unknown();
    errors.push_back(error);
    outputs.insert(outputs.end(), std::begin(output), std::end(output));
  }
  if (!edges.is_array()) throw_field_error(source, "network.edges", describe_json(edges), "must be an array");
  std::vector<GrowingNeuralGas::Edge> edge_list;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const std::string key = "network.edges[" + std::to_string(e) + "]";
    const nlohmann::json& edge = edges[e];
    if (!edge.is_array() || edge.size() != 3 || !edge[0].is_number_integer() || !edge[1].is_number_integer() ||
        !edge[2].is_number_integer()) {
      throw_field_error(source, key, describe_json(edge), "must be [node a, node b, age] (integers)");
    }
    edge_list.push_back({edge[0].get<int>(), edge[1].get<int>(), edge[2].get<int>()});
  }
  GrowingNeuralGasConfig gng = learner.reinforce.gng;
  gng.outputs = ReinforceGng::kOutputs;
  try {
    GrowingNeuralGas restored(gng, std::move(positions), std::move(errors), std::move(outputs),
                              std::move(edge_list), signals);
    return ApproachPolicy{task,   learner, ReinforceGng(learner.reinforce, std::move(restored)), seed, episodes,
                          database_run};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": network: " + e.what());
  }
}

void write_policy_file(const std::string& path, const ApproachPolicy& policy) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!out) throw std::invalid_argument(path + ": cannot write the policy file (is the directory there and writable?)");
    out << policy_to_json(policy).dump() << '\n';
    if (!out.flush()) throw std::invalid_argument(path + ": writing the policy file failed");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::invalid_argument(path + ": cannot move the finished policy file into place");
  }
}

ApproachPolicy read_policy_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot open the policy file");
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(path + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
  return policy_from_json(document, path);
}

}  // namespace teamtune::learning
