// The NLopt search (the only place that includes <nlopt.hpp>): any derivative-free NLopt
// algorithm by its stable name, maximising a function of the point that the coordinator
// supplies (a trial, or its stored replay).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tuner/run_config.h"

namespace teamtune::tuner {

// The derivative-free algorithms this NLopt build offers (LN_*, GN_*, and those that
// need a local sub-algorithm), by nlopt_algorithm_to_string.
std::vector<std::string> derivative_free_algorithms();
// Checks an algorithm name; throws std::invalid_argument "<flag> = 'X': ..." listing the
// valid names when it is unknown, needs gradients or is not compiled in.
void check_algorithm(std::string_view name, std::string_view flag);
// MLSL and AUGLAG run a local algorithm (--local-algorithm) inside.
bool needs_local_algorithm(std::string_view name);

struct SearchSpec {
  std::string algorithm;
  std::string local_algorithm;  // when needs_local_algorithm(algorithm)
  std::uint64_t seed = 1;       // nlopt_srand
  std::vector<double> lower;
  std::vector<double> upper;
  std::vector<double> start;
  double initial_step = 0.25;
  StoppingRules stopping;
};

// Called with the number of the evaluation (1, 2, ...) and the point; returns the value
// to maximise, or nothing to end the search before this point is evaluated.
using PointFunction = std::function<std::optional<double>(int number, std::span<const double> x)>;

struct SearchEnd {
  int evaluations = 0;        // points answered
  std::string nlopt_result;   // e.g. "MAXEVAL_REACHED", "FTOL_REACHED", "FORCED_STOP"
  bool stopped = false;       // the function ended it
};

// Runs NLopt to its end. An exception thrown by `f` ends the search and is rethrown
// here unchanged.
SearchEnd run_search(const SearchSpec& spec, const PointFunction& f);

}  // namespace teamtune::tuner
