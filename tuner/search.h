// The search (search.cpp, search_cmaes.cpp: the only places that include <nlopt.hpp> and
// pagmo): any derivative-free NLopt algorithm by its stable name, one point at a time, or
// CMA-ES (pagmo), one generation at a time; either maximises a function of the point that
// the coordinator supplies (a trial, or its stored replay).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tuner/stopping_rules.h"

namespace teamtune::tuner {

// pagmo's CMA-ES, the one population search (run_population_search).
inline constexpr const char* kCmaesAlgorithm = "CMAES";

// The derivative-free algorithms this NLopt build offers (LN_*, GN_*, and those that
// need a local sub-algorithm), by nlopt_algorithm_to_string.
std::vector<std::string> derivative_free_algorithms();
// Checks an algorithm name (an NLopt one or CMAES); throws std::invalid_argument
// "<flag> = 'X': ..." listing the valid names when it is unknown, needs gradients or is
// not compiled in. RunConfig::check makes this check and the two below for a search.
void check_algorithm(std::string_view name, std::string_view flag);
// The same for the local algorithm of MLSL or AUGLAG, which NLopt runs: CMAES is refused.
void check_local_algorithm(std::string_view name, std::string_view flag);
// MLSL and AUGLAG run a local algorithm (--local-algorithm) inside.
bool needs_local_algorithm(std::string_view name);
// CMAES: run by run_population_search, a generation at a time; the others by run_search.
bool is_population_algorithm(std::string_view name);
// Checks that the stopping rules mean something to the algorithm: NLopt's tolerances
// (--ftol-rel, --ftol-abs, --xtol-rel, --xtol-abs) do not for CMAES, whose values are noisy
// match results; throws std::invalid_argument naming the flag.
void check_stopping_rules(std::string_view algorithm, const StoppingRules& stopping);

struct SearchSpec {
  std::string algorithm;
  std::string local_algorithm;  // when needs_local_algorithm(algorithm)
  std::uint64_t seed = 1;       // nlopt_srand; CMAES: folded to pagmo's 32 bits (cmaes_seed)
  std::vector<double> lower;
  std::vector<double> upper;
  std::vector<double> start;
  double initial_step = 0.25;
  StoppingRules stopping;
  std::optional<int> population;  // CMAES: lambda, the points of a generation (>= 5)
  // CMAES: evaluate each generation's recombination point too (see run_population_search)
  bool recombination_points = false;
};

// Called with the number of the evaluation (1, 2, ...) and the point; returns the value
// to maximise, or nothing to end the search before this point is evaluated.
using PointFunction = std::function<std::optional<double>(int number, std::span<const double> x)>;

struct SearchEnd {
  int evaluations = 0;        // points answered
  // Why the search ended, by NLopt's names of its results (what a finished run stores as
  // its reason): NLopt's own, e.g. "MAXEVAL_REACHED", "FTOL_REACHED", "FORCED_STOP"; CMAES
  // ends with one of "MAXEVAL_REACHED", "STOPVAL_REACHED", "FORCED_STOP"; a sweep or a
  // screen with "ALL_POINTS_PLAYED" or "FORCED_STOP"
  std::string reason;
  bool stopped = false;       // the function ended it
};

// Runs NLopt to its end. An exception thrown by `f` ends the search and is rethrown
// here unchanged.
SearchEnd run_search(const SearchSpec& spec, const PointFunction& f);

// Called with the number of the first evaluation of a batch and the batch's points;
// returns one value per point (to maximise), or nothing to end the search before the
// batch is evaluated. Point i of the batch is evaluation first_number + i.
using BatchFunction =
    std::function<std::optional<std::vector<double>>(int first_number, const std::vector<std::vector<double>>& points)>;

// CMA-ES (pagmo::cmaes of pagmo 2.18), a generation at a time: each generation's lambda
// points are one batch, so that the coordinator can play all of their matches at once.
//
// - Batches: evaluation 1 is spec.start alone (clamped into the bounds), CMA-ES's first
//   mean; its value is not used by CMA-ES (only by stopval and the caller's best). Then
//   generation g is evaluations 2 + (g - 1) lambda ... 1 + g lambda. The last batch is cut
//   to the first points of its generation when spec.stopping.max_evals is reached, so the
//   budget is exact and the points of a run are a prefix of those of a longer one.
// - spec.recombination_points: each batch after the second starts with the previous
//   generation's recombination point, CMA-ES's own estimate of the optimum: the weighted
//   mean of its best half by value (recombination_point). Its value is not told to
//   CMA-ES; it is there for the race, which can only choose among evaluated points, and
//   under noise the mean is far closer to the optimum than any sampled point. Generation g
//   (g >= 2) is then evaluations 2 + (g - 1) lambda + (g - 1) ... and its recombination
//   point the evaluation before it.
// - spec.population is lambda; absent: 4 + floor(3 ln n), at least pagmo's 5.
// - spec.initial_step is the first generation's standard deviation in the units of x (of
//   the widest coordinate; pagmo scales each coordinate's by its width, so on the tuner's
//   box, where all widths are equal, it is that of every coordinate).
// - Points are clipped into [lower, upper] (pagmo's force_bounds): the batch holds the
//   points that are evaluated and that CMA-ES learns from, and clipped points may repeat.
// - Ends: f returns nothing ("FORCED_STOP", stopped), max_evals ("MAXEVAL_REACHED"), a
//   batch with a value >= stopval ("STOPVAL_REACHED"); without either rule it runs until f
//   ends it. pagmo's own ftol/xtol exits are off (0). NLopt's tolerances are refused
//   (check_stopping_rules).
// - Deterministic: the same spec and the same values give the same points, bit for bit,
//   with the same pagmo build (libpagmo does the arithmetic). pagmo runs on the calling
//   thread and starts no threads; f is called on the calling thread, between pagmo calls.
// An exception thrown by `f` ends the search and is rethrown here unchanged.
SearchEnd run_population_search(const SearchSpec& spec, const BatchFunction& f);

// sum_i w_i x_(i) over the mu = lambda / 2 best points by value (highest first), with
// CMA-ES's weights w_i proportional to ln(mu + 1/2) - ln(i), i = 1 .. mu: the mean
// CMA-ES moves to after the generation (pagmo's update has no learning rate for it).
std::vector<double> recombination_point(const std::vector<std::vector<double>>& points,
                                        const std::vector<double>& values);

// pagmo's 32-bit seed for a 64-bit run seed: the two halves xor'ed (seeds < 2^32 are kept).
unsigned cmaes_seed(std::uint64_t seed);

// The generations of run_population_search one at a time (ask, evaluate, tell). Each ask
// evolves a copy of pagmo's algorithm (memory = true keeps CMA-ES's whole state, its
// random engine included, in the object) and of the population one generation with a
// problem that records the points it is asked to evaluate; tell evolves the real ones
// with a problem that answers those points from the values, checking that pagmo asks for
// the same points bit for bit, in the same order. After an exception it is not to be used.
class CmaesGenerations {
 public:
  // @throws std::invalid_argument for bounds, start, population or step pagmo cannot use.
  explicit CmaesGenerations(const SearchSpec& spec);
  ~CmaesGenerations();
  CmaesGenerations(const CmaesGenerations&) = delete;
  CmaesGenerations& operator=(const CmaesGenerations&) = delete;

  int lambda() const;
  // The next batch: first the start point alone, then a generation; the same again until
  // tell.
  const std::vector<std::vector<double>>& ask();
  // The values of ask()'s points, in order; moves CMA-ES on to the next generation.
  // @throws std::logic_error when pagmo asks for other points than ask() returned (it
  // would mean that pagmo's generation depends on more than the copied state).
  void tell(const std::vector<double>& values);
  // The points pagmo's real pass asked for in the last tell (for tests: ask()'s points).
  const std::vector<std::vector<double>>& told_points() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace teamtune::tuner
