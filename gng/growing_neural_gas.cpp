#include "gng/growing_neural_gas.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "base/text.h"

namespace teamtune::gng {

GrowingNeuralGas::GrowingNeuralGas(const GrowingNeuralGasConfig& config, std::span<const double> first,
                                   std::span<const double> second, std::span<const double> initial_outputs)
    : config_(config) {
  if (config.dimension < 1 || first.size() != static_cast<std::size_t>(config.dimension) ||
      second.size() != first.size()) {
    throw std::invalid_argument("growing neural gas: the initial nodes must have " +
                                std::to_string(config.dimension) + " coordinates");
  }
  if (config.outputs < 0 || initial_outputs.size() != static_cast<std::size_t>(config.outputs)) {
    throw std::invalid_argument("growing neural gas: " + std::to_string(config.outputs) +
                                " initial outputs expected");
  }
  if (config.max_nodes < 2) throw std::invalid_argument("growing neural gas: max_nodes must be >= 2");
  positions_.assign(first.begin(), first.end());
  positions_.insert(positions_.end(), second.begin(), second.end());
  errors_.assign(2, 0.0);
  for (int i = 0; i < 2; ++i) outputs_.insert(outputs_.end(), initial_outputs.begin(), initial_outputs.end());
}

GrowingNeuralGas::GrowingNeuralGas(const GrowingNeuralGasConfig& config, std::vector<double> positions,
                                   std::vector<double> errors, std::vector<double> outputs, std::vector<Edge> edges,
                                   std::int64_t signals)
    : config_(config),
      positions_(std::move(positions)),
      errors_(std::move(errors)),
      outputs_(std::move(outputs)),
      edges_(std::move(edges)),
      signals_(signals) {
  const std::size_t n = errors_.size();
  if (config.dimension < 1 || n < 2 || positions_.size() != n * static_cast<std::size_t>(config.dimension) ||
      outputs_.size() != n * static_cast<std::size_t>(config.outputs)) {
    throw std::invalid_argument("growing neural gas: inconsistent node data (" + std::to_string(n) + " nodes)");
  }
  if (n > static_cast<std::size_t>(config.max_nodes)) {
    throw std::invalid_argument("growing neural gas: " + std::to_string(n) + " nodes exceed max_nodes " +
                                std::to_string(config.max_nodes));
  }
  for (const Edge& edge : edges_) {
    if (edge.a < 0 || edge.b <= edge.a || edge.b >= static_cast<int>(n) || edge.age < 0) {
      throw std::invalid_argument("growing neural gas: invalid edge " + std::to_string(edge.a) + "-" +
                                  std::to_string(edge.b));
    }
  }
}

std::span<const double> GrowingNeuralGas::position(int node) const {
  return {positions_.data() + static_cast<std::size_t>(node) * config_.dimension,
          static_cast<std::size_t>(config_.dimension)};
}

std::span<double> GrowingNeuralGas::outputs(int node) {
  return {outputs_.data() + static_cast<std::size_t>(node) * config_.outputs, static_cast<std::size_t>(config_.outputs)};
}

std::span<const double> GrowingNeuralGas::outputs(int node) const {
  return {outputs_.data() + static_cast<std::size_t>(node) * config_.outputs, static_cast<std::size_t>(config_.outputs)};
}

double GrowingNeuralGas::squared_distance(int node, std::span<const double> x) const {
  const double* w = positions_.data() + static_cast<std::size_t>(node) * config_.dimension;
  double sum = 0;
  for (int k = 0; k < config_.dimension; ++k) {
    const double d = w[k] - x[k];
    sum += d * d;
  }
  return sum;
}

// A NaN has no nearest node: nearest_two would return -1, which adapt would use as an index.
void GrowingNeuralGas::check_finite(std::span<const double> x) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument("growing neural gas: signal coordinate " + std::to_string(i + 1) + " = " +
                                  base::exact_text(x[i]) + ": must be a finite number");
    }
  }
}

std::pair<int, int> GrowingNeuralGas::nearest_two(std::span<const double> x) const {
  int first = -1;
  int second = -1;
  double first_distance = std::numeric_limits<double>::infinity();
  double second_distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < size(); ++i) {
    const double d = squared_distance(i, x);
    if (d < first_distance) {
      second = first;
      second_distance = first_distance;
      first = i;
      first_distance = d;
    } else if (d < second_distance) {
      second = i;
      second_distance = d;
    }
  }
  return {first, second};
}

int GrowingNeuralGas::find_edge(int a, int b) const {
  if (a > b) std::swap(a, b);
  for (std::size_t e = 0; e < edges_.size(); ++e) {
    if (edges_[e].a == a && edges_[e].b == b) return static_cast<int>(e);
  }
  return -1;
}

bool GrowingNeuralGas::connected(int a, int b) const { return find_edge(a, b) >= 0; }

std::vector<int> GrowingNeuralGas::neighbours(int node) const {
  std::vector<int> result;
  for (const Edge& edge : edges_) {
    if (edge.a == node) result.push_back(edge.b);
    if (edge.b == node) result.push_back(edge.a);
  }
  std::sort(result.begin(), result.end());
  return result;
}

int GrowingNeuralGas::adapt(std::span<const double> signal) {
  if (signal.size() != static_cast<std::size_t>(config_.dimension)) {
    throw std::invalid_argument("growing neural gas: a signal must have " + std::to_string(config_.dimension) +
                                " coordinates");
  }
  check_finite(signal);
  auto [s1, s2] = nearest_two(signal);
  // finite coordinates whose squared distance to every node overflows (1e200) leave no
  // nearest node; refused before anything changes
  if (s1 < 0 || s2 < 0) {
    throw std::invalid_argument("growing neural gas: the signal is too far from every node (its squared distance "
                                "is beyond a double's range)");
  }
  ++signals_;
  widths_stale_ = true;

  // age the winner's edges, accumulate its quantisation error
  for (Edge& edge : edges_) {
    if (edge.a == s1 || edge.b == s1) ++edge.age;
  }
  errors_[s1] += squared_distance(s1, signal);

  // move the winner and its neighbours towards the signal
  auto move = [this, &signal](int node, double rate) {
    double* w = positions_.data() + static_cast<std::size_t>(node) * config_.dimension;
    for (int k = 0; k < config_.dimension; ++k) w[k] += rate * (signal[k] - w[k]);
  };
  move(s1, config_.winner_rate);
  for (const Edge& edge : edges_) {
    if (edge.a == s1) move(edge.b, config_.neighbour_rate);
    if (edge.b == s1) move(edge.a, config_.neighbour_rate);
  }

  // connect the two winners with a fresh edge
  const int edge = find_edge(s1, s2);
  if (edge >= 0) {
    edges_[edge].age = 0;
  } else {
    edges_.push_back({std::min(s1, s2), std::max(s1, s2), 0});
  }

  // remove old edges, then the nodes they left isolated (never below two nodes)
  std::erase_if(edges_, [this](const Edge& e) { return e.age > config_.max_edge_age; });
  for (int node = size() - 1; node >= 0 && size() > 2; --node) {
    if (node == s1) continue;
    const bool isolated =
        std::none_of(edges_.begin(), edges_.end(), [node](const Edge& e) { return e.a == node || e.b == node; });
    if (isolated) {
      remove_node(node);
      if (node < s1) --s1;
    }
  }

  if (signals_ % config_.insertion_interval == 0 && size() < config_.max_nodes) insert_node();

  for (double& error : errors_) error *= config_.error_decay;
  return s1;
}

void GrowingNeuralGas::remove_node(int node) {
  const auto d = static_cast<std::size_t>(config_.dimension);
  const auto k = static_cast<std::size_t>(config_.outputs);
  const auto n = static_cast<std::size_t>(node);
  positions_.erase(positions_.begin() + static_cast<std::ptrdiff_t>(n * d),
                   positions_.begin() + static_cast<std::ptrdiff_t>((n + 1) * d));
  outputs_.erase(outputs_.begin() + static_cast<std::ptrdiff_t>(n * k),
                 outputs_.begin() + static_cast<std::ptrdiff_t>((n + 1) * k));
  errors_.erase(errors_.begin() + node);
  for (Edge& edge : edges_) {
    if (edge.a > node) --edge.a;
    if (edge.b > node) --edge.b;
  }
}

void GrowingNeuralGas::insert_node() {
  const int q = static_cast<int>(std::max_element(errors_.begin(), errors_.end()) - errors_.begin());
  int f = -1;
  for (const int neighbour : neighbours(q)) {
    if (f < 0 || errors_[neighbour] > errors_[f]) f = neighbour;
  }
  if (f < 0) return;  // q has no neighbour yet (only before the first signal connected it)
  const int r = size();
  // computed before appending: appending may move the storage the spans point into
  std::vector<double> position_r(config_.dimension);
  for (int k = 0; k < config_.dimension; ++k) position_r[k] = 0.5 * (position(q)[k] + position(f)[k]);
  std::vector<double> outputs_r(config_.outputs);
  for (int k = 0; k < config_.outputs; ++k) outputs_r[k] = 0.5 * (outputs(q)[k] + outputs(f)[k]);
  positions_.insert(positions_.end(), position_r.begin(), position_r.end());
  outputs_.insert(outputs_.end(), outputs_r.begin(), outputs_r.end());
  edges_.erase(edges_.begin() + find_edge(q, f));
  edges_.push_back({q, r, 0});
  edges_.push_back({f, r, 0});
  errors_[q] *= config_.insertion_error_factor;
  errors_[f] *= config_.insertion_error_factor;
  errors_.push_back(errors_[q]);
}

void GrowingNeuralGas::refresh_widths() const {
  const int n = size();
  std::vector<double> length_sum(n, 0.0);
  std::vector<int> degree(n, 0);
  double total = 0;
  for (const Edge& edge : edges_) {
    const double length = std::sqrt(squared_distance(edge.a, position(edge.b)));
    length_sum[edge.a] += length;
    length_sum[edge.b] += length;
    ++degree[edge.a];
    ++degree[edge.b];
    total += length;
  }
  // a node without edges (only possible before the first signals) takes the mean edge
  // length, or the distance to its nearest node when there are no edges at all
  widths_.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    double length = 0;
    if (degree[i] > 0) {
      length = length_sum[i] / degree[i];
    } else if (!edges_.empty()) {
      length = total / static_cast<double>(edges_.size());
    } else {
      double nearest = std::numeric_limits<double>::infinity();
      for (int j = 0; j < n; ++j) {
        if (j != i) nearest = std::min(nearest, squared_distance(j, position(i)));
      }
      length = std::sqrt(nearest);
    }
    widths_[i] = config_.width_factor * std::max(length, 1e-9);
  }
  widths_stale_ = false;
}

double GrowingNeuralGas::width(int node) const {
  if (widths_stale_) refresh_widths();
  return widths_[node];
}

void GrowingNeuralGas::activations(std::span<const double> x, std::vector<double>& phi) const {
  check_finite(x);
  if (widths_stale_) refresh_widths();
  const int n = size();
  phi.resize(n);
  // in the log domain, shifted by the largest exponent, so far-away inputs still give a
  // proper convex combination (of the Gaussians that fall off slowest there) instead of 0 / 0
  double largest = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    phi[i] = -squared_distance(i, x) / (2.0 * widths_[i] * widths_[i]);
    largest = std::max(largest, phi[i]);
  }
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    phi[i] = std::exp(phi[i] - largest);
    sum += phi[i];
  }
  for (int i = 0; i < n; ++i) phi[i] /= sum;
}

}  // namespace teamtune::gng
