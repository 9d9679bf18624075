#include "tuner/search.h"

#include <nlopt.hpp>

#include <algorithm>
#include <exception>
#include <stdexcept>

#include "base/field_error.h"
#include "tuner/run_flags.h"

namespace teamtune::tuner {
namespace {

bool compiled(nlopt_algorithm algorithm) {
  return std::string_view(nlopt_algorithm_name(algorithm)).find("NOT COMPILED") == std::string_view::npos;
}

bool derivative_free(std::string_view name) {
  return name.starts_with("LN_") || name.starts_with("GN_") || name.starts_with("G_MLSL") || name.starts_with("AUGLAG");
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

struct Callback {
  const PointFunction* f = nullptr;
  nlopt::opt* optimizer = nullptr;
  int evaluations = 0;
  bool stopped = false;
  std::exception_ptr error;
};

double evaluate(const std::vector<double>& x, std::vector<double>& /*gradient*/, void* data) {
  auto* callback = static_cast<Callback*>(data);
  // some algorithms may call once more after a forced stop: answer without evaluating
  if (callback->stopped || callback->error) return -HUGE_VAL;
  try {
    const std::optional<double> value = (*callback->f)(callback->evaluations + 1, x);
    if (!value) {
      callback->stopped = true;
      callback->optimizer->force_stop();
      return -HUGE_VAL;
    }
    ++callback->evaluations;
    return *value;
  } catch (...) {
    callback->error = std::current_exception();
    callback->optimizer->force_stop();
    return -HUGE_VAL;
  }
}

}  // namespace

std::vector<std::string> derivative_free_algorithms() {
  std::vector<std::string> names;
  for (int a = 0; a < NLOPT_NUM_ALGORITHMS; ++a) {
    const auto algorithm = static_cast<nlopt_algorithm>(a);
    const std::string name = nlopt_algorithm_to_string(algorithm);
    if (compiled(algorithm) && derivative_free(name)) names.push_back(name);
  }
  return names;
}

namespace {

void check_nlopt_algorithm(std::string_view name, std::string_view flag, const std::vector<std::string>& valid_names) {
  const std::string text(name);
  const int algorithm = nlopt_algorithm_from_string(text.c_str());
  const std::string head = std::string(flag) + " = '" + text + "': ";
  const std::string valid = " (valid: " + joined(valid_names) + ")";
  if (algorithm < 0) throw std::invalid_argument(head + "unknown NLopt algorithm" + valid);
  if (!compiled(static_cast<nlopt_algorithm>(algorithm))) {
    throw std::invalid_argument(head + "not compiled into this NLopt" + valid);
  }
  if (!derivative_free(text)) {
    throw std::invalid_argument(head + "needs gradients, which a match objective does not have" + valid);
  }
}

}  // namespace

void check_algorithm(std::string_view name, std::string_view flag) {
  if (is_population_algorithm(name)) return;
  std::vector<std::string> valid = derivative_free_algorithms();
  valid.emplace_back(kCmaesAlgorithm);
  check_nlopt_algorithm(name, flag, valid);
}

void check_local_algorithm(std::string_view name, std::string_view flag) {
  if (is_population_algorithm(name)) {
    throw std::invalid_argument(std::string(flag) + " = '" + std::string(name) +
                                "': a population search, which NLopt cannot run inside " +
                                "MLSL or AUGLAG (valid: " + joined(derivative_free_algorithms()) + ")");
  }
  check_nlopt_algorithm(name, flag, derivative_free_algorithms());
}

bool needs_local_algorithm(std::string_view name) {
  return name.find("MLSL") != std::string_view::npos || name.find("AUGLAG") != std::string_view::npos;
}

bool is_population_algorithm(std::string_view name) { return name == kCmaesAlgorithm; }

void check_stopping_rules(std::string_view algorithm, const StoppingRules& stopping) {
  if (!is_population_algorithm(algorithm)) return;
  const std::pair<const char*, const std::optional<double>*> tolerances[] = {{kFtolRelFlag, &stopping.ftol_rel},
                                                                            {kFtolAbsFlag, &stopping.ftol_abs},
                                                                            {kXtolRelFlag, &stopping.xtol_rel},
                                                                            {kXtolAbsFlag, &stopping.xtol_abs}};
  for (const auto& [flag, value] : tolerances) {
    if (*value) {
      throw base::field_error("", flag, base::shown_number(**value),
                              "an NLopt tolerance, which " + std::string(algorithm) + " does not use (stop it with " +
                                  kMaxEvalsFlag + ", " + kMaxTimeFlag + " or " + kStopvalFlag + ")");
    }
  }
}

SearchEnd run_search(const SearchSpec& spec, const PointFunction& f) {
  // NLopt would only say "unknown algorithm"
  if (is_population_algorithm(spec.algorithm)) {
    throw std::invalid_argument(spec.algorithm + " is a population search: run_population_search runs it");
  }
  if (needs_local_algorithm(spec.algorithm)) check_local_algorithm(spec.local_algorithm, kLocalAlgorithmFlag);
  const auto n = static_cast<unsigned>(spec.start.size());
  // seeds NLopt's generator on this thread; without it stochastic algorithms use the clock
  nlopt::srand(static_cast<unsigned long>(spec.seed));
  nlopt::opt optimizer(spec.algorithm.c_str(), n);
  optimizer.set_lower_bounds(spec.lower);
  optimizer.set_upper_bounds(spec.upper);
  optimizer.set_initial_step(std::vector<double>(n, spec.initial_step));
  const StoppingRules& stop = spec.stopping;
  if (stop.max_evals) optimizer.set_maxeval(*stop.max_evals);
  if (stop.stopval) optimizer.set_stopval(*stop.stopval);
  if (stop.ftol_rel) optimizer.set_ftol_rel(*stop.ftol_rel);
  if (stop.ftol_abs) optimizer.set_ftol_abs(*stop.ftol_abs);
  if (stop.xtol_rel) optimizer.set_xtol_rel(*stop.xtol_rel);
  if (stop.xtol_abs) optimizer.set_xtol_abs(*stop.xtol_abs);
  if (needs_local_algorithm(spec.algorithm)) {
    nlopt::opt local(spec.local_algorithm.c_str(), n);
    local.set_xtol_rel(1e-2);
    local.set_initial_step(std::vector<double>(n, spec.initial_step));
    optimizer.set_local_optimizer(local);
  }
  Callback callback;
  callback.f = &f;
  callback.optimizer = &optimizer;
  optimizer.set_max_objective(evaluate, &callback);

  std::vector<double> x = spec.start;
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::clamp(x[i], spec.lower[i], spec.upper[i]);
  double best = 0;
  SearchEnd end;
  try {
    end.reason = nlopt_result_to_string(static_cast<nlopt_result>(optimizer.optimize(x, best)));
  } catch (const nlopt::forced_stop&) {
    end.reason = "FORCED_STOP";
  } catch (const nlopt::roundoff_limited&) {
    end.reason = "ROUNDOFF_LIMITED";
  } catch (const std::invalid_argument& e) {
    if (callback.error) std::rethrow_exception(callback.error);
    throw std::invalid_argument(std::string("NLopt refused the settings of ") + spec.algorithm + ": " + e.what());
  } catch (const std::runtime_error&) {
    if (!callback.error) throw;
  }
  if (callback.error) std::rethrow_exception(callback.error);
  end.evaluations = callback.evaluations;
  end.stopped = callback.stopped;
  return end;
}

}  // namespace teamtune::tuner
