// The stored form of an extended Growing Neural Gas, for the policy files that hold one
// (docs/FILE-FORMATS.md, "Approach policy" and "Kick policy"): the settings it learns by,
// with the bounds a network accepts, and its state — input signals seen, nodes and
// edges — each listed once for the binder of base/json_fields.h. A file lays out a node's
// outputs in groups under keys of its own (OutputGroup); the rest is the same in every
// file.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/json_fields.h"
#include "gng/growing_neural_gas.h"

namespace teamtune::gng {

// The settings of GrowingNeuralGasConfig a network learns by, with their bounds. The
// dimension and the outputs per node are the owner's to fix (and to store, if it may
// choose them).
template <class Fields, class Config>
void bind_settings(Fields& f, Config& c) {
  f.field("winner_rate", c.winner_rate, base::Bounds{0, 1});
  f.field("neighbour_rate", c.neighbour_rate, base::Bounds{0, 1});
  f.field("insertion_interval", c.insertion_interval, base::Bounds{1, 1e9});
  f.field("max_edge_age", c.max_edge_age, base::Bounds{1, 1e9});
  f.field("insertion_error_factor", c.insertion_error_factor, base::Bounds{0, 1});
  f.field("error_decay", c.error_decay, base::Bounds{0, 1});
  f.field("max_nodes", c.max_nodes, base::Bounds{2, 100000});
  f.field("width_factor", c.width_factor, base::Bounds{1e-6, 1e6});
}

// Settings made in code held to the same bounds. Throws base::field_error
// "<source>: <prefix><key> = <value>: <rule>" for the first one out of them.
void check_settings(const GrowingNeuralGasConfig& config, const std::string& source, std::string_view prefix);

// A run of a node's outputs stored under one key: `size` values as an array, or one
// value as a number (`scalar`).
struct OutputGroup {
  const char* key = "";
  int size = 1;
  bool scalar = false;
  base::Need need = base::kOptional;
};

// A network's state as a file holds it.
struct StoredNetwork {
  struct Node {
    std::vector<double> position;
    double error = 0;             // accumulated GNG error
    std::vector<double> outputs;  // the groups' values, in the groups' order
  };
  std::int64_t signals = 0;                // input signals seen (the insertion clock)
  std::vector<Node> nodes;
  std::vector<std::array<int, 3>> edges;  // node a, node b, age
};

StoredNetwork stored_network(const GrowingNeuralGas& network);

// The network of `config` (dimension and outputs included) with the stored state. Throws
// base::field_error "<source>: network.nodes[i].position = ...: must be an array of
// <dimension> numbers<dimension_note>" for a position of another length, and
// std::invalid_argument "<source>: network: ..." for nodes and edges that do not make a
// network.
GrowingNeuralGas restored_network(const GrowingNeuralGasConfig& config, const StoredNetwork& stored,
                                  const std::string& source, std::string_view dimension_note = {});

// The state's members: `signals`, `nodes` (each `position`, `error` and the groups of
// `outputs`, in order) and `edges` (`[a, b, age]`).
template <class Fields, class Network>
void bind_state(Fields& f, Network& network, std::span<const OutputGroup> outputs) {
  f.field("signals", network.signals);
  f.items(
      "nodes", network.nodes,
      [&](auto& node) {
        f.field("position", node.position, base::kRequired);
        f.field("error", node.error);
        std::size_t at = 0;
        for (const OutputGroup& group : outputs) {
          const auto size = static_cast<std::size_t>(group.size);
          if constexpr (Fields::kReading) {
            if (group.scalar) {
              double value = 0;
              f.field(group.key, value, group.need);
              node.outputs.push_back(value);
            } else {
              const nlohmann::json* member = f.raw(group.key, group.need);
              if (member != nullptr && member->is_array() && member->size() != size) {
                f.fail(group.key, "must be an array of " + std::to_string(size) + " values");
              }
              std::vector<double> values(size, 0.0);
              f.field(group.key, values, group.need);
              node.outputs.insert(node.outputs.end(), values.begin(), values.end());
            }
          } else {
            const auto first = node.outputs.begin() + static_cast<std::ptrdiff_t>(at);
            if (group.scalar) {
              f.field(group.key, *first);
            } else {
              f.field(group.key, std::vector<double>(first, first + static_cast<std::ptrdiff_t>(size)));
            }
          }
          at += size;
        }
      },
      base::kRequired);
  f.field("edges", network.edges, base::kRequired);
}

}  // namespace teamtune::gng
