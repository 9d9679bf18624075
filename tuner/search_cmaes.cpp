// CMA-ES from pagmo 2.18 (the only file that includes pagmo), a generation per batch.
//
// pagmo 2.18's cmaes::evolve samples all lambda points of a generation first and then
// evaluates them one by one (pop.set_x, in order), with no batch evaluator (that came in
// 2.19). To hand a whole generation to the caller at once, each generation runs twice:
// a probe on copies of the algorithm and the population, whose problem records the
// points and answers a placeholder, then the real pass, whose problem answers the
// recorded points from the caller's values. Both passes start from the same state (the
// algorithm is copied whole, its std::mt19937 included, and evolve makes its normal
// distribution afresh each call), so they sample the same points; the real pass checks
// that bit for bit. CMA-ES itself stays pagmo's.
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include "tuner/search.h"

namespace teamtune::tuner {
namespace {

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](double p, double q) {
    return std::bit_cast<std::uint64_t>(p) == std::bit_cast<std::uint64_t>(q);
  });
}

// Between CMA-ES and the problem pagmo evaluates: the probe records the points pagmo
// asks for; the real pass answers them from the batch's values.
struct Exchange {
  bool answering = false;
  std::vector<std::vector<double>> asked;            // both passes: in pagmo's order
  const std::vector<std::vector<double>>* batch = nullptr;  // the real pass: the probe's points
  const std::vector<double>* values = nullptr;              // ... and their values
  std::thread::id thread;  // the caller's: evaluations must not move to pagmo's threads
};

// pagmo's user-defined problem: the box, and a fitness (minimised) from the exchange.
// Copies share the exchange, as the probe's copy of the population must.
class GenerationProblem {
 public:
  GenerationProblem() = default;  // pagmo needs it; never evaluated
  GenerationProblem(Exchange* exchange, std::vector<double> lower, std::vector<double> upper)
      : exchange_(exchange), lower_(std::move(lower)), upper_(std::move(upper)) {}

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (exchange_ == nullptr) throw std::logic_error("CMA-ES: a copy of the problem without its generation");
    if (std::this_thread::get_id() != exchange_->thread) {
      throw std::logic_error("CMA-ES: pagmo evaluates on another thread than the caller's");
    }
    Exchange& e = *exchange_;
    const std::size_t i = e.asked.size();
    e.asked.push_back(x);
    if (!e.answering) return {0.0};  // the probe: its generation is thrown away
    if (i >= e.batch->size() || !same_bits(x, (*e.batch)[i])) {
      throw std::logic_error("CMA-ES: pagmo asks for point " + std::to_string(i + 1) +
                             " of the generation other than the probe did");
    }
    return {-(*e.values)[i]};  // pagmo minimises
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const { return {lower_, upper_}; }
  std::string get_name() const { return "teamtune generation"; }

 private:
  Exchange* exchange_ = nullptr;
  pagmo::vector_double lower_;
  pagmo::vector_double upper_;
};

int default_lambda(std::size_t n) {
  // Hansen's default; pagmo's cmaes refuses populations below 5
  return std::max(5, 4 + static_cast<int>(std::floor(3 * std::log(static_cast<double>(n)))));
}

void check_spec(const SearchSpec& spec) {
  const std::size_t n = spec.start.size();
  if (n == 0) throw std::invalid_argument("CMAES: no coordinates to search");
  if (spec.lower.size() != n || spec.upper.size() != n) {
    throw std::invalid_argument("CMAES: " + std::to_string(spec.lower.size()) + " lower and " +
                                std::to_string(spec.upper.size()) + " upper bounds for " + std::to_string(n) +
                                " coordinates");
  }
  for (std::size_t i = 0; i < n; ++i) {
    // pagmo refuses infinite bounds; CMA-ES has nothing to search on a fixed coordinate
    if (!(std::isfinite(spec.lower[i]) && std::isfinite(spec.upper[i]) && spec.lower[i] < spec.upper[i])) {
      throw std::invalid_argument("CMAES: coordinate " + std::to_string(i + 1) +
                                  " needs finite bounds with lower < upper");
    }
    if (!std::isfinite(spec.start[i])) {
      throw std::invalid_argument("CMAES: coordinate " + std::to_string(i + 1) + " of the start is not finite");
    }
  }
  if (spec.population && *spec.population < 5) {
    throw std::invalid_argument("CMAES: population = " + std::to_string(*spec.population) +
                                ": pagmo's CMA-ES needs at least 5 points a generation");
  }
  if (!(std::isfinite(spec.initial_step) && spec.initial_step > 0)) {
    throw std::invalid_argument("CMAES: the initial step must be > 0");
  }
}

std::vector<double> clamped_start(const SearchSpec& spec) {
  std::vector<double> x = spec.start;
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], spec.lower[i], spec.upper[i]);
  return x;
}

pagmo::cmaes make_cmaes(const SearchSpec& spec) {
  // pagmo's first step of coordinate j is sigma0 (ub_j - lb_j) (its D starts as the box's
  // widths): the widest coordinate's is initial_step
  double widest = 0;
  for (std::size_t i = 0; i < spec.start.size(); ++i) widest = std::max(widest, spec.upper[i] - spec.lower[i]);
  const double sigma0 = spec.initial_step / widest;
  // one generation per evolve; ftol = xtol = 0: pagmo's exits, which compare the
  // population's best and worst (all equal at the start), never end a run; memory keeps
  // the state from one evolve to the next; force_bounds clips the points into the box
  return pagmo::cmaes(1u, -1, -1, -1, -1, sigma0, 0, 0, true, true, cmaes_seed(spec.seed));
}

}  // namespace

unsigned cmaes_seed(std::uint64_t seed) { return static_cast<unsigned>((seed ^ (seed >> 32)) & 0xffffffffU); }

struct CmaesGenerations::State {
  explicit State(const SearchSpec& spec)
      : start(clamped_start(spec)),
        lambda(spec.population ? *spec.population : default_lambda(spec.start.size())),
        algorithm(make_cmaes(spec)),
        // an explicit seed: the default draws from pagmo's random device (the population's
        // engine only makes the individuals' ids); no individuals yet, so nothing evaluated
        population(pagmo::problem(GenerationProblem(&exchange, spec.lower, spec.upper)), 0u, cmaes_seed(spec.seed)) {
    exchange.thread = std::this_thread::get_id();
  }

  Exchange exchange;  // before `population`, whose problem points to it
  std::vector<double> start;
  int lambda = 0;
  pagmo::cmaes algorithm;
  pagmo::population population;
  bool started = false;  // the start point was told: the population holds lambda copies of it
  bool asked = false;    // `batch` waits for its values
  std::vector<std::vector<double>> batch;
  std::vector<std::vector<double>> told;
};

CmaesGenerations::CmaesGenerations(const SearchSpec& spec) {
  check_spec(spec);
  state_ = std::make_unique<State>(spec);
}

CmaesGenerations::~CmaesGenerations() = default;

int CmaesGenerations::lambda() const { return state_->lambda; }

const std::vector<std::vector<double>>& CmaesGenerations::ask() {
  State& s = *state_;
  if (s.asked) return s.batch;
  if (!s.started) {
    s.batch = {s.start};
  } else {
    s.exchange.answering = false;
    s.exchange.asked.clear();
    pagmo::cmaes probe = s.algorithm;
    probe.evolve(s.population);  // a copy of the population, with a copy of the problem
    s.batch = std::move(s.exchange.asked);
    s.exchange.asked.clear();
    if (s.batch.size() != static_cast<std::size_t>(s.lambda)) {
      throw std::logic_error("CMA-ES: pagmo asked for " + std::to_string(s.batch.size()) + " points of a generation of " +
                             std::to_string(s.lambda));
    }
  }
  s.asked = true;
  return s.batch;
}

void CmaesGenerations::tell(const std::vector<double>& values) {
  State& s = *state_;
  if (!s.asked) throw std::logic_error("CMA-ES: tell without ask");
  if (values.size() != s.batch.size()) {
    throw std::logic_error("CMA-ES: " + std::to_string(values.size()) + " values for a batch of " +
                           std::to_string(s.batch.size()) + " points");
  }
  if (!s.started) {
    // lambda copies of the start: pagmo's first mean is the population's best, the start
    for (int i = 0; i < s.lambda; ++i) s.population.push_back(s.start, {-values[0]});
    s.started = true;
    s.told = s.batch;
  } else {
    s.exchange.answering = true;
    s.exchange.batch = &s.batch;
    s.exchange.values = &values;
    s.exchange.asked.clear();
    s.population = s.algorithm.evolve(s.population);
    s.exchange.batch = nullptr;
    s.exchange.values = nullptr;
    s.told = std::move(s.exchange.asked);
    s.exchange.asked.clear();
    if (s.told.size() != s.batch.size()) {
      throw std::logic_error("CMA-ES: pagmo asked for " + std::to_string(s.told.size()) + " of the " +
                             std::to_string(s.batch.size()) + " points of the probe");
    }
  }
  s.asked = false;
}

const std::vector<std::vector<double>>& CmaesGenerations::told_points() const { return state_->told; }

std::vector<double> recombination_point(const std::vector<std::vector<double>>& points,
                                        const std::vector<double>& values) {
  if (points.empty() || points.size() != values.size()) throw std::logic_error("recombination_point: bad generation");
  std::vector<std::size_t> order(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  // best first; ties to the earlier point, so the result does not depend on the sort
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] > values[b]; });
  const std::size_t mu = std::max<std::size_t>(1, points.size() / 2);
  std::vector<double> weights(mu);
  double total = 0;
  for (std::size_t i = 0; i < mu; ++i) {
    weights[i] = std::log(static_cast<double>(mu) + 0.5) - std::log(static_cast<double>(i + 1));
    total += weights[i];
  }
  std::vector<double> mean(points.front().size(), 0.0);
  for (std::size_t i = 0; i < mu; ++i) {
    const std::vector<double>& x = points[order[i]];
    for (std::size_t d = 0; d < mean.size(); ++d) mean[d] += weights[i] / total * x[d];
  }
  return mean;
}

SearchEnd run_population_search(const SearchSpec& spec, const BatchFunction& f) {
  if (!is_population_algorithm(spec.algorithm)) {
    throw std::invalid_argument(spec.algorithm + " is not a population search: run_search runs it");
  }
  check_stopping_rules(spec.algorithm, spec.stopping);
  CmaesGenerations generations(spec);
  const StoppingRules& stop = spec.stopping;
  // as NLopt's maxeval: 0 or less is no limit
  const int budget = stop.max_evals.value_or(0);
  SearchEnd end;
  std::optional<std::vector<double>> recombined;  // the last generation's, still to be evaluated
  bool start_batch = true;
  for (;;) {
    const std::vector<std::vector<double>>& generation = generations.ask();
    std::vector<std::vector<double>> points;
    if (recombined) points.push_back(*recombined);
    points.insert(points.end(), generation.begin(), generation.end());
    // the last batch of a budget: its first points
    if (budget > 0 && budget - end.evaluations < static_cast<int>(points.size())) {
      points.resize(static_cast<std::size_t>(budget - end.evaluations));
    }
    const std::optional<std::vector<double>> values = f(end.evaluations + 1, points);
    if (!values) {
      end.stopped = true;
      end.reason = "FORCED_STOP";
      return end;
    }
    if (values->size() != points.size()) {
      throw std::logic_error("CMA-ES: " + std::to_string(values->size()) + " values for a batch of " +
                             std::to_string(points.size()) + " points");
    }
    end.evaluations += static_cast<int>(points.size());
    if (stop.stopval && std::any_of(values->begin(), values->end(), [&](double v) { return v >= *stop.stopval; })) {
      end.reason = "STOPVAL_REACHED";
      return end;
    }
    if (budget > 0 && end.evaluations >= budget) {
      end.reason = "MAXEVAL_REACHED";
      return end;
    }
    const std::vector<double> own(values->begin() + (recombined ? 1 : 0), values->end());
    // the start alone (evaluation 1) is no generation to recombine
    std::optional<std::vector<double>> next;
    if (spec.recombination_points && !start_batch) next = recombination_point(generation, own);
    generations.tell(own);
    recombined = std::move(next);
    start_batch = false;
  }
}

}  // namespace teamtune::tuner
