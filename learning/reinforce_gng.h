// ReinforceGng: a Gaussian REINFORCE actor and a TD(lambda) critic on one extended
// Growing Neural Gas (Mainz Rolling Brains team description, RoboCup 2005, §4; Flentge
// 2005; Williams 1992, Fritzke 1995, Sutton & Barto 2000 ch. 6-7).
//
// Every GNG node i carries three weights: m_i, s_i and v_i. With the normalised RBF
// activations phi_i(x) of the GNG,
//   mu(x) = sum phi_i m_i,   ln sigma(x) = sum phi_i s_i,   V(x) = sum phi_i v_i.
// The action is drawn from N(mu(x), sigma(x)). An action of A > 1 components has A
// independent Gaussian units on the same network and critic (node weights m_i,1..A,
// s_i,1..A, v_i): the log density is their sum, so each unit learns as one would alone
// from the common TD error. After each step the TD error
//   delta = r + gamma V(x') - V(x)        (V(x') = 0 at the end of an episode)
// moves the critic along its trace of phi and the actor along its traces of phi times
// Williams' eligibilities (mean with step size alpha sigma^2, see gaussian_policy.h) of
// the action actually taken: samples are clipped to +-action_bound, so the eligibility is
// that of the Gaussian censored there.
// The weights stay in bounds (|m_i| <= mean_limit, s_i in [ln min_sigma, ln max_sigma]),
// so mu and sigma are always convex combinations within them.
//
// The GNG sees an episode's states, in order, once the episode has ended: the features
// are fixed within an episode, which keeps the eligibility traces consistent.
#pragma once

#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/random.h"
#include "gng/growing_neural_gas.h"

namespace teamtune::base {
class JsonReader;
class JsonWriter;
}  // namespace teamtune::base

namespace teamtune::learning {

struct ReinforceGngConfig {
  gng::GrowingNeuralGasConfig gng;        // `outputs` is set to 3 by the learner
  double discount = 1.0;             // gamma; 1: the return is minus the episode's cost
  double trace_decay = 0.8;          // lambda of the actor's and the critic's traces
  double critic_rate = 0.1;          // alpha of the critic
  double mean_rate = 0.1;            // alpha of the mean (times sigma^2, Williams)
  double sigma_rate = 0.02;          // alpha of ln sigma
  double initial_sigma = 0.5;        // sigma of every new network
  double min_sigma = 0.02;           // sigma stays in [min_sigma, max_sigma]
  double max_sigma = 1.0;
  double mean_limit = 1.0;           // |mu| <= this
  double action_bound = 1.0;         // actions are clipped to +-this (the censored Gaussian's eligibility)
  double initial_value = 0;          // V of every new network
  bool adapt_network = true;         // present each episode's states to the GNG
  int actions = 1;                   // A, components of an action (written to files only when > 1)

  // Keys mirror the members (gng nested); a missing key keeps its value in `defaults`.
  static ReinforceGngConfig from_json(const nlohmann::json& document, const std::string& source,
                                      const ReinforceGngConfig& defaults);
  nlohmann::json to_json() const;
  // `prefix` goes before the keys in messages (e.g. "learner.reinforce.").
  void check(const std::string& source, std::string_view prefix = "") const;
};

// The config's members for base/json_fields.h: one list reads and writes it.
void bind_fields(base::JsonReader& fields, ReinforceGngConfig& config);
void bind_fields(base::JsonWriter& fields, const ReinforceGngConfig& config);

class ReinforceGng {
 public:
  // Output channels of a node: the A means, the A log sigmas, the value; for one
  // component, as the constants say.
  static constexpr int kMean = 0;
  static constexpr int kLogSigma = 1;
  static constexpr int kValue = 2;
  static constexpr int kOutputs = 3;
  static constexpr int outputs_for(int actions) { return 2 * actions + 1; }
  int mean_channel(int component) const { return component; }
  int log_sigma_channel(int component) const { return config_.actions + component; }
  int value_channel() const { return 2 * config_.actions; }

  // A new network: two nodes drawn uniformly from [-1, 1]^dimension with `seed`.
  ReinforceGng(const ReinforceGngConfig& config, std::uint64_t seed);
  // A trained network (from a policy file).
  ReinforceGng(const ReinforceGngConfig& config, gng::GrowingNeuralGas network);

  struct Output {
    double mean = 0;
    double sigma = 0;
    double value = 0;
  };
  Output evaluate(std::span<const double> x) const;  // the first component's mean and sigma

  // One episode of learning: begin at x0, then per decision sample an action, act, and
  // learn from the reward and the next state (empty at the end of the episode).
  void begin_episode(std::span<const double> x);
  // A sample of N(mu(x), sigma(x)), clipped to +-action_bound (one component).
  double sample_action(base::Random& exploration);
  // A samples, one normal each in component order, clipped likewise.
  void sample_actions(base::Random& exploration, std::span<double> actions);
  void learn(double reward, std::span<const double> next);
  void end_episode();

  // The TD error of the last learn() call.
  double last_td_error() const { return last_td_error_; }
  const ReinforceGngConfig& config() const { return config_; }
  const gng::GrowingNeuralGas& network() const { return network_; }

 private:
  void set_current(std::span<const double> x);
  void clamp_weights(int node);

  ReinforceGngConfig config_;
  gng::GrowingNeuralGas network_;
  // the current episode
  std::vector<double> phi_;          // activations of the current state
  double current_value_ = 0;
  std::vector<double> current_mean_;   // per component
  std::vector<double> current_sigma_;
  std::vector<double> action_;
  std::vector<double> critic_trace_;
  std::vector<double> mean_trace_;     // node-major: node i's A components together
  std::vector<double> sigma_trace_;
  std::vector<double> episode_states_;     // flattened, for the GNG at the end
  std::vector<double> next_phi_;
  std::vector<double> mean_steps_;               // learn()'s per-component scratch
  std::vector<double> log_sigma_eligibilities_;
  double last_td_error_ = 0;
  bool in_episode_ = false;
};

}  // namespace teamtune::learning
