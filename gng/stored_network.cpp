#include "gng/stored_network.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

#include "base/field_error.h"
#include "base/text.h"

namespace teamtune::gng {
namespace {

// The binder's member list walked over values made in code: each number is held to its
// bounds, as a reader holds a file's.
class BoundsCheck {
 public:
  static constexpr bool kReading = false;

  BoundsCheck(const std::string& source, std::string_view prefix) : source_(source), prefix_(prefix) {}

  template <class T>
  void field(std::string_view key, const T& value, base::Bounds bounds, base::Need = base::kOptional) const {
    const auto number = static_cast<double>(value);
    if (!(number >= bounds.lo && number <= bounds.hi)) {
      throw base::field_error(source_, prefix_ + std::string(key), base::exact_text(number), base::bounds_rule(bounds));
    }
  }

 private:
  const std::string& source_;
  std::string prefix_;
};

}  // namespace

void check_settings(const GrowingNeuralGasConfig& config, const std::string& source, std::string_view prefix) {
  BoundsCheck check(source, prefix);
  bind_settings(check, config);
}

StoredNetwork stored_network(const GrowingNeuralGas& network) {
  StoredNetwork stored;
  stored.signals = network.signals();
  for (int i = 0; i < network.size(); ++i) {
    const std::span<const double> position = network.position(i);
    const std::span<const double> outputs = network.outputs(i);
    stored.nodes.push_back({std::vector<double>(position.begin(), position.end()), network.error(i),
                            std::vector<double>(outputs.begin(), outputs.end())});
  }
  for (const GrowingNeuralGas::Edge& edge : network.edges()) stored.edges.push_back({edge.a, edge.b, edge.age});
  return stored;
}

GrowingNeuralGas restored_network(const GrowingNeuralGasConfig& config, const StoredNetwork& stored,
                                  const std::string& source, std::string_view dimension_note) {
  const auto dimension = static_cast<std::size_t>(config.dimension);
  std::vector<double> positions;
  std::vector<double> errors;
  std::vector<double> outputs;
  for (std::size_t i = 0; i < stored.nodes.size(); ++i) {
    const StoredNetwork::Node& node = stored.nodes[i];
    if (node.position.size() != dimension) {
      throw base::field_error(source, "network.nodes[" + std::to_string(i) + "].position",
                              base::shown_json(nlohmann::json(node.position)),
                              "must be an array of " + std::to_string(dimension) + " numbers" +
                                  std::string(dimension_note));
    }
    positions.insert(positions.end(), node.position.begin(), node.position.end());
    errors.push_back(node.error);
    outputs.insert(outputs.end(), node.outputs.begin(), node.outputs.end());
  }
  std::vector<GrowingNeuralGas::Edge> edges;
  for (const auto& [a, b, age] : stored.edges) edges.push_back({a, b, age});
  try {
    return GrowingNeuralGas(config, std::move(positions), std::move(errors), std::move(outputs), std::move(edges),
                            stored.signals);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": network: " + e.what());
  }
}

}  // namespace teamtune::gng
