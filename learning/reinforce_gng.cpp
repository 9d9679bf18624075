#include "learning/reinforce_gng.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "learning/gaussian_policy.h"
#include "base/field_error.h"
#include "base/json_fields.h"
#include "base/text.h"
#include "gng/stored_network.h"

namespace teamtune::learning {
namespace {

gng::GrowingNeuralGasConfig with_outputs(gng::GrowingNeuralGasConfig gng, int actions) {
  gng.outputs = ReinforceGng::outputs_for(actions);
  return gng;
}

gng::GrowingNeuralGas new_network(const ReinforceGngConfig& config, std::uint64_t seed) {
  config.check("reinforce_gng config");
  base::Random random(seed);
  const int d = config.gng.dimension;
  std::vector<double> first(d);
  std::vector<double> second(d);
  for (double& x : first) x = random.uniform(-1, 1);
  for (double& x : second) x = random.uniform(-1, 1);
  std::vector<double> outputs(static_cast<std::size_t>(config.actions), 0.0);
  outputs.insert(outputs.end(), static_cast<std::size_t>(config.actions), std::log(config.initial_sigma));
  outputs.push_back(config.initial_value);
  return gng::GrowingNeuralGas(with_outputs(config.gng, config.actions), first, second, outputs);
}

}  // namespace

namespace {

template <class Fields, class Config>
void bind(Fields& f, Config& c) {
  f.section("gng", [&] {
    f.field("dimension", c.gng.dimension);
    gng::bind_settings(f, c.gng);
  });
  f.field("discount", c.discount);
  f.field("trace_decay", c.trace_decay);
  f.field("critic_rate", c.critic_rate);
  f.field("mean_rate", c.mean_rate);
  f.field("sigma_rate", c.sigma_rate);
  f.field("initial_sigma", c.initial_sigma);
  f.field("min_sigma", c.min_sigma);
  f.field("max_sigma", c.max_sigma);
  f.field("mean_limit", c.mean_limit);
  f.field("action_bound", c.action_bound);
  f.field("initial_value", c.initial_value);
  f.field("adapt_network", c.adapt_network);
  if (Fields::kReading || c.actions != 1) f.field("actions", c.actions);
}

}  // namespace

void bind_fields(base::JsonReader& fields, ReinforceGngConfig& config) { bind(fields, config); }
void bind_fields(base::JsonWriter& fields, const ReinforceGngConfig& config) { bind(fields, config); }

ReinforceGngConfig ReinforceGngConfig::from_json(const nlohmann::json& document, const std::string& source,
                                                 const ReinforceGngConfig& defaults) {
  ReinforceGngConfig config = base::read_document<ReinforceGngConfig>(document, source, defaults);
  config.check(source);
  return config;
}

nlohmann::json ReinforceGngConfig::to_json() const {
  return base::write_document(*this);
}

void ReinforceGngConfig::check(const std::string& source, std::string_view prefix) const {
  auto in_range = [&](const char* key, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi)) {
      throw base::field_error(source, std::string(prefix) + key, base::exact_text(value),
                              base::bounds_rule(base::Bounds{lo, hi}));
    }
  };
  in_range("gng.dimension", gng.dimension, 1, 64);
  gng::check_settings(gng, source, std::string(prefix) + "gng.");
  in_range("discount", discount, 0, 1);
  in_range("trace_decay", trace_decay, 0, 1);
  in_range("critic_rate", critic_rate, 0, 10);
  in_range("mean_rate", mean_rate, 0, 10);
  in_range("sigma_rate", sigma_rate, 0, 10);
  in_range("min_sigma", min_sigma, 1e-9, 1e9);
  in_range("max_sigma", max_sigma, min_sigma, 1e9);
  in_range("initial_sigma", initial_sigma, min_sigma, max_sigma);
  in_range("mean_limit", mean_limit, 0, 1e9);
  in_range("action_bound", action_bound, 1e-9, 1e9);
  in_range("initial_value", initial_value, -1e9, 1e9);
  in_range("actions", actions, 1, 16);
}

ReinforceGng::ReinforceGng(const ReinforceGngConfig& config, std::uint64_t seed)
    : config_(config), network_(new_network(config, seed)) {
  config_.gng.outputs = outputs_for(config_.actions);
}

ReinforceGng::ReinforceGng(const ReinforceGngConfig& config, gng::GrowingNeuralGas network)
    : config_(config), network_(std::move(network)) {
  config_.check("reinforce_gng config");
  config_.gng.outputs = outputs_for(config_.actions);
  if (network_.config().outputs != config_.gng.outputs || network_.config().dimension != config_.gng.dimension) {
    throw std::invalid_argument("reinforce_gng: the network must have " + std::to_string(config_.gng.outputs) +
                                " outputs per node and dimension " + std::to_string(config_.gng.dimension));
  }
}

ReinforceGng::Output ReinforceGng::evaluate(std::span<const double> x) const {
  std::vector<double> phi;
  network_.activations(x, phi);
  Output output;
  double log_sigma = 0;
  for (int i = 0; i < network_.size(); ++i) {
    const std::span<const double> w = network_.outputs(i);
    output.mean += phi[i] * w[mean_channel(0)];
    log_sigma += phi[i] * w[log_sigma_channel(0)];
    output.value += phi[i] * w[value_channel()];
  }
  output.sigma = std::exp(log_sigma);
  return output;
}

void ReinforceGng::set_current(std::span<const double> x) {
  const auto actions = static_cast<std::size_t>(config_.actions);
  current_value_ = 0;
  current_mean_.assign(actions, 0.0);
  current_sigma_.assign(actions, 0.0);  // the log sigmas until the end
  for (int i = 0; i < network_.size(); ++i) {
    const std::span<const double> w = network_.outputs(i);
    for (std::size_t a = 0; a < actions; ++a) {
      current_mean_[a] += phi_[i] * w[mean_channel(static_cast<int>(a))];
      current_sigma_[a] += phi_[i] * w[log_sigma_channel(static_cast<int>(a))];
    }
    current_value_ += phi_[i] * w[value_channel()];
  }
  for (double& sigma : current_sigma_) sigma = std::exp(sigma);
  episode_states_.insert(episode_states_.end(), x.begin(), x.end());
}

void ReinforceGng::begin_episode(std::span<const double> x) {
  if (x.size() != static_cast<std::size_t>(config_.gng.dimension)) {
    throw std::invalid_argument("reinforce_gng: a state must have " + std::to_string(config_.gng.dimension) +
                                " features");
  }
  const auto n = static_cast<std::size_t>(network_.size());
  const auto actions = static_cast<std::size_t>(config_.actions);
  critic_trace_.assign(n, 0.0);
  mean_trace_.assign(n * actions, 0.0);
  sigma_trace_.assign(n * actions, 0.0);
  action_.assign(actions, 0.0);
  episode_states_.clear();
  network_.activations(x, phi_);
  set_current(x);
  in_episode_ = true;
}

double ReinforceGng::sample_action(base::Random& exploration) {
  double action = 0;
  sample_actions(exploration, std::span<double>(&action, 1));
  return action;
}

void ReinforceGng::sample_actions(base::Random& exploration, std::span<double> actions) {
  if (actions.size() != static_cast<std::size_t>(config_.actions)) {
    throw std::invalid_argument("reinforce_gng: an action has " + std::to_string(config_.actions) + " components");
  }
  for (std::size_t a = 0; a < actions.size(); ++a) {
    const double sample = current_mean_[a] + current_sigma_[a] * exploration.normal();
    action_[a] = std::clamp(sample, -config_.action_bound, config_.action_bound);
    actions[a] = action_[a];
  }
}

void ReinforceGng::learn(double reward, std::span<const double> next) {
  if (!in_episode_) throw std::logic_error("reinforce_gng: learn() outside an episode");
  double next_value = 0;
  if (!next.empty()) {
    network_.activations(next, next_phi_);
    for (int i = 0; i < network_.size(); ++i) next_value += next_phi_[i] * network_.outputs(i)[value_channel()];
  }
  const double td_error = reward + config_.discount * next_value - current_value_;
  last_td_error_ = td_error;

  const int actions = config_.actions;
  mean_steps_.resize(static_cast<std::size_t>(actions));
  log_sigma_eligibilities_.resize(static_cast<std::size_t>(actions));
  for (int a = 0; a < actions; ++a) {
    const double sigma = current_sigma_[a];
    const GaussianEligibility eligibility =
        censored_gaussian_eligibility(action_[a], current_mean_[a], sigma, config_.action_bound);
    // Williams' alpha sigma^2 for the mean: the trace holds (a - mu) phi
    mean_steps_[a] = eligibility.mean * sigma * sigma;
    log_sigma_eligibilities_[a] = eligibility.log_sigma;
  }
  const double decay = config_.discount * config_.trace_decay;
  for (int i = 0; i < network_.size(); ++i) {
    critic_trace_[i] = decay * critic_trace_[i] + phi_[i];
    const std::span<double> w = network_.outputs(i);
    w[value_channel()] += config_.critic_rate * td_error * critic_trace_[i];
    for (int a = 0; a < actions; ++a) {
      const std::size_t t = static_cast<std::size_t>(i) * static_cast<std::size_t>(actions) + static_cast<std::size_t>(a);
      mean_trace_[t] = decay * mean_trace_[t] + mean_steps_[a] * phi_[i];
      sigma_trace_[t] = decay * sigma_trace_[t] + log_sigma_eligibilities_[a] * phi_[i];
      w[mean_channel(a)] += config_.mean_rate * td_error * mean_trace_[t];
      w[log_sigma_channel(a)] += config_.sigma_rate * td_error * sigma_trace_[t];
    }
    clamp_weights(i);
  }
  if (!next.empty()) {
    phi_.swap(next_phi_);
    set_current(next);
  }
}

void ReinforceGng::clamp_weights(int node) {
  const std::span<double> w = network_.outputs(node);
  for (int a = 0; a < config_.actions; ++a) {
    w[mean_channel(a)] = std::clamp(w[mean_channel(a)], -config_.mean_limit, config_.mean_limit);
    w[log_sigma_channel(a)] =
        std::clamp(w[log_sigma_channel(a)], std::log(config_.min_sigma), std::log(config_.max_sigma));
  }
}

void ReinforceGng::end_episode() {
  if (!in_episode_) return;
  in_episode_ = false;
  if (!config_.adapt_network) return;
  const auto d = static_cast<std::size_t>(config_.gng.dimension);
  const std::size_t states = episode_states_.size() / d;
  for (std::size_t t = 0; t < states; ++t) network_.adapt(std::span<const double>(episode_states_.data() + t * d, d));
}

}  // namespace teamtune::learning
