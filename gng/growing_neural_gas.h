// An extended Growing Neural Gas (Fritzke 1995, "A growing neural gas network learns
// topologies", NIPS 7).
//
// Fritzke's rules, for each input signal x:
//   1. the nearest node s1 and the second nearest s2;
//   2. every edge of s1 ages by one;
//   3. error(s1) += |w_s1 - x|^2;
//   4. w_s1 moves towards x by winner_rate, s1's topological neighbours by neighbour_rate;
//   5. the edge s1-s2 is created or its age reset to 0;
//   6. edges older than max_edge_age are removed, then nodes left without edges;
//   7. every insertion_interval signals a node r is inserted half way between the node q
//      of largest error and q's neighbour f of largest error; q-f is replaced by q-r and
//      r-f; error(q) and error(f) are multiplied by insertion_error_factor and r gets
//      the new error(q);
//   8. every error is multiplied by error_decay.
// Extensions (docs/LEARNING.md):
//   - at most max_nodes nodes: at the bound, step 7 does nothing;
//   - every node carries `outputs` values (the weights of a function approximator); an
//     inserted node gets the mean of q's and f's, so insertion keeps the function smooth;
//   - the nodes are used as a normalised radial-basis-function network: node i's
//     Gaussian has width width_factor x the mean length of its edges, so resolution follows
//     the density of the signals;
// Everything is deterministic: ties go to the lower node index, nodes keep their order.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace teamtune::gng {

struct GrowingNeuralGasConfig {
  int dimension = 2;                    // of the input space
  int outputs = 0;                      // values per node
  double winner_rate = 0.05;            // epsilon_b
  double neighbour_rate = 0.0006;       // epsilon_n
  int insertion_interval = 100;         // lambda, signals between insertions
  int max_edge_age = 50;                // a_max
  double insertion_error_factor = 0.5;  // alpha
  double error_decay = 0.995;           // d, every error x d after each signal
  int max_nodes = 200;                  // extension: upper bound of the node count
  double width_factor = 1.0;            // extension: RBF width / mean incident edge length
};

class GrowingNeuralGas {
 public:
  struct Edge {
    int a = 0;  // a < b
    int b = 0;
    int age = 0;
  };

  // Two nodes at `first` and `second`, unconnected, both with `initial_outputs`
  // (config.outputs values). Throws std::invalid_argument on inconsistent sizes.
  GrowingNeuralGas(const GrowingNeuralGasConfig& config, std::span<const double> first,
                   std::span<const double> second, std::span<const double> initial_outputs);

  // A network restored from its parts (policy files); checks sizes and edge indices.
  GrowingNeuralGas(const GrowingNeuralGasConfig& config, std::vector<double> positions, std::vector<double> errors,
                   std::vector<double> outputs, std::vector<Edge> edges, std::int64_t signals);

  // Fritzke's steps 1-8 for one input signal; returns the winner s1 (its index after any
  // removal in this step). A signal with a non-finite coordinate, or so far from every
  // node that the squared distances overflow, throws std::invalid_argument and changes
  // nothing.
  int adapt(std::span<const double> signal);

  // The nearest and second nearest node (squared Euclidean distance, lower index on ties).
  std::pair<int, int> nearest_two(std::span<const double> x) const;
  // The normalised Gaussian activations phi_i(x) (they sum to 1), one per node; a
  // non-finite x throws std::invalid_argument.
  void activations(std::span<const double> x, std::vector<double>& phi) const;

  const GrowingNeuralGasConfig& config() const { return config_; }
  int size() const { return static_cast<int>(errors_.size()); }
  std::span<const double> position(int node) const;
  double error(int node) const { return errors_[node]; }
  std::span<double> outputs(int node);
  std::span<const double> outputs(int node) const;
  const std::vector<Edge>& edges() const { return edges_; }
  bool connected(int a, int b) const;
  std::vector<int> neighbours(int node) const;
  // The RBF width of a node (input units).
  double width(int node) const;
  std::int64_t signals() const { return signals_; }

  const std::vector<double>& positions() const { return positions_; }
  const std::vector<double>& errors() const { return errors_; }
  const std::vector<double>& all_outputs() const { return outputs_; }

 private:
  static void check_finite(std::span<const double> x);
  double squared_distance(int node, std::span<const double> x) const;
  int find_edge(int a, int b) const;
  void remove_node(int node);
  void insert_node();
  void refresh_widths() const;

  GrowingNeuralGasConfig config_;
  std::vector<double> positions_;  // size() x dimension
  std::vector<double> errors_;     // size()
  std::vector<double> outputs_;    // size() x outputs
  std::vector<Edge> edges_;
  std::int64_t signals_ = 0;
  // cache of the RBF widths, recomputed after a change of positions or edges
  mutable std::vector<double> widths_;
  mutable bool widths_stale_ = true;
};

}  // namespace teamtune::gng
