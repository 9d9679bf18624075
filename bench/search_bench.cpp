// The search benchmark (docs/TUNING.md, "The search benchmark"): each search strategy
// tunes a noisy test function with a known optimum through the real coordinator — the
// search, racing, the trial database, resume bookkeeping — with FunctionExecutor in place
// of matches, on one budget of "matches". For every strategy and repetition it reports
// the true value of the returned best (the run's best trial: the highest training value,
// or the final race's choice with racing), its regret (optimum minus that), the training
// value the run believed in (the winner's curse is the gap), and the trials until a
// trial's true value first came within --within of the optimum.
//
//   search_bench [--situations LIST] [--noise SD] [--seed-share S] [--fall F] [--budget M]
//                [--matches K] [--repeats R] [--within D] [--shape sphere|ellipsoid]
//                [--strategies LIST] [--race-level L] [--race-max-blocks B]
//                [--final-candidates C] [--final-blocks F] [--json]
//
// --fall is how far below the optimum the start lies (the default weights are a good
// but not optimal point); --noise is the standard deviation of one match's value.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "agent/team.h"
#include "base/random.h"
#include "base/statistics.h"
#include "db/reader.h"
#include "tuner/function_executor.h"
#include "tuner/stored_run.h"
#include "process/progress.h"
#include "tuner/tuner.h"

namespace {

using namespace teamtune;

struct Options {
  // the space of the overnight experiment (docs/TUNING.md): every goal of our three
  // possession situations, 27 coordinates
  std::vector<std::string> situations = {"ours_defence", "ours_midfield", "ours_attack"};
  double noise = 1.0;
  double seed_share = 0.5;
  double fall = 0.3;
  long budget = 8000;
  int matches = 16;
  int repeats = 5;
  double within = 0.05;
  tuner::NoisyFunction::Shape shape = tuner::NoisyFunction::Shape::kEllipsoid;
  std::vector<std::string> strategies = {"LN_COBYLA", "LN_SBPLX", "CMAES", "CMAES+race"};
  tuner::RaceRules race;  // for the strategies with +race
  bool json = false;
};

struct Result {
  std::string strategy;
  int repeat = 0;
  int trials = 0;
  long matches = 0;
  double best_true = 0;      // f at the returned best
  double best_training = 0;  // the objective the run stored for it
  double start_true = 0;
  double top = 0;
  std::optional<int> trials_to_within;  // first trial whose true value is within --within of the top
};

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, ',');) parts.push_back(part);
  return parts;
}

tuner::RunConfig run_config(const Options& options, const std::string& strategy, int repeat) {
  tuner::RunConfig config;
  const bool race = strategy.size() > 5 && strategy.substr(strategy.size() - 5) == "+race";
  config.algorithm = race ? strategy.substr(0, strategy.size() - 5) : strategy;
  config.seed = 1000 + static_cast<std::uint64_t>(repeat);
  config.situations = tuner::parse_situations(options.situations, "--situations");
  config.objective = tuner::Objective::parse("xg", "--objective");
  config.matches = options.matches;
  config.opponents = {agent::parse_team_spec("chaser")};
  config.first_seed = 1 + 100000 * static_cast<std::uint64_t>(repeat);
  config.validation_matches = 0;
  config.stopping.max_matches = options.budget;
  if (race) config.race = options.race;
  return config;
}

// The optimum: a random point inside the box, at a distance from the start that puts the
// start `fall` below the top.
tuner::NoisyFunction function(const Options& options, const tuner::ParameterSpace& space, int repeat) {
  tuner::NoisyFunction f;
  f.shape = options.shape;
  f.noise = options.noise;
  f.seed_share = options.seed_share;
  f.seed = 77 + static_cast<std::uint64_t>(repeat);
  const std::vector<double> start = space.start_point();
  base::Random random(base::derive_seed(f.seed, 0x6f7074));
  std::vector<double> direction(start.size());
  for (double& e : direction) e = random.normal();
  f.optimum = start;
  f.top = 0;
  // scale so that f(start) = -fall with the optimum 0.2 away per coordinate on average
  double norm = 0;
  for (const double e : direction) norm += e * e;
  norm = std::sqrt(norm / static_cast<double>(start.size()));
  for (std::size_t i = 0; i < start.size(); ++i) {
    f.optimum[i] = std::clamp(start[i] + 0.2 * direction[i] / norm, 0.05, 0.95);
  }
  f.scale = 1;
  f.scale = options.fall / std::max(1e-9, f.top - f.value(start));
  return f;
}

Result run(const Options& options, const std::string& strategy, int repeat, const std::filesystem::path& dir) {
  tuner::TuneRequest request;
  request.database = dir / (strategy + "-" + std::to_string(repeat) + ".db");
  request.run_name = "bench";
  request.config = run_config(options, strategy, repeat);
  const tuner::ParameterSpace space = request.config.space();
  tuner::FunctionExecutor executor(space, function(options, space, repeat));
  std::ostringstream quiet;
  process::Progress progress(process::ProgressMode::kQuiet, quiet);
  const tuner::TuneOutcome outcome = tuner::tune(request, executor, progress, nullptr);
  const tuner::NoisyFunction& f = executor.function();

  Result result;
  result.strategy = strategy;
  result.repeat = repeat;
  result.trials = outcome.trials;
  result.matches = executor.matches_played();
  result.top = f.top;
  result.start_true = f.value(space.start_point());
  db::Reader reader(request.database);
  for (const db::TrialSummary& trial : reader.trials(outcome.run_id, db::TrialOrder::kNumber)) {
    const auto detail = reader.trial(trial.id);
    const double value = f.value(space.point(tuner::weights_of(detail->params, request.config, "bench")));
    if (!result.trials_to_within && f.top - value <= options.within) result.trials_to_within = trial.number;
    if (outcome.best_trial_id && trial.id == *outcome.best_trial_id) {
      result.best_true = value;
      result.best_training = trial.objective.value_or(0);
    }
  }
  return result;
}

Options parse(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(flag + ": needs a value");
      return argv[++i];
    };
    if (flag == "--situations") options.situations = split(value());
    else if (flag == "--noise") options.noise = std::stod(value());
    else if (flag == "--seed-share") options.seed_share = std::stod(value());
    else if (flag == "--fall") options.fall = std::stod(value());
    else if (flag == "--budget") options.budget = std::stol(value());
    else if (flag == "--matches") options.matches = std::stoi(value());
    else if (flag == "--repeats") options.repeats = std::stoi(value());
    else if (flag == "--within") options.within = std::stod(value());
    else if (flag == "--shape") {
      const std::string shape = value();
      if (shape != "sphere" && shape != "ellipsoid") throw std::invalid_argument("--shape: sphere or ellipsoid, not " + shape);
      options.shape = shape == "sphere" ? tuner::NoisyFunction::Shape::kSphere : tuner::NoisyFunction::Shape::kEllipsoid;
    } else if (flag == "--strategies") options.strategies = split(value());
    else if (flag == "--race-level") options.race.level = std::stod(value());
    else if (flag == "--race-max-blocks") options.race.max_blocks = std::stoi(value());
    else if (flag == "--final-candidates") options.race.final_candidates = std::stoi(value());
    else if (flag == "--final-blocks") options.race.final_blocks = std::stoi(value());
    else if (flag == "--json") options.json = true;
    else throw std::invalid_argument("unknown option " + flag);
  }
  if (options.noise < 0 || options.seed_share < 0 || options.seed_share > 1 ||
      options.fall <= 0 || options.budget < options.matches || options.repeats < 1) {
    throw std::invalid_argument("out-of-range option (see the header of bench/search_bench.cpp)");
  }
  return options;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  try {
    options = parse(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "search_bench: " << e.what() << "\n";
    return 2;
  }
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("teamtune-search-bench-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  nlohmann::json rows = nlohmann::json::array();
  std::printf("%-12s %9s %9s %9s %9s %9s %12s\n", "strategy", "trials", "matches", "true", "regret", "training",
              "to within");
  for (const std::string& strategy : options.strategies) {
    std::vector<double> truths, regrets, trainings, trials, matches, reached;
    int reached_count = 0;
    for (int repeat = 0; repeat < options.repeats; ++repeat) {
      const Result r = run(options, strategy, repeat, dir);
      std::fprintf(stderr, "%s repeat %d: %d trials, true %.4f (start %.4f), training %.4f%s\n", strategy.c_str(),
                   repeat, r.trials, r.best_true, r.start_true, r.best_training,
                   r.trials_to_within ? (", within at trial " + std::to_string(*r.trials_to_within)).c_str() : "");
      truths.push_back(r.best_true);
      regrets.push_back(r.top - r.best_true);
      trainings.push_back(r.best_training);
      trials.push_back(r.trials);
      matches.push_back(static_cast<double>(r.matches));
      // a run that never came within counts as needing more trials than any run had
      reached.push_back(r.trials_to_within ? *r.trials_to_within : 1e9);
      reached_count += r.trials_to_within ? 1 : 0;
      rows.push_back({{"strategy", strategy},
                      {"repeat", repeat},
                      {"trials", r.trials},
                      {"matches", r.matches},
                      {"best_true", r.best_true},
                      {"best_training", r.best_training},
                      {"start_true", r.start_true},
                      {"trials_to_within", r.trials_to_within ? nlohmann::json(*r.trials_to_within) : nlohmann::json()}});
    }
    const double reached_median = base::median(reached);
    std::printf("%-12s %9.0f %9.0f %9.4f %9.4f %9.4f %7s (%d/%d)\n", strategy.c_str(), base::median(trials), base::median(matches),
                base::median(truths), base::median(regrets), base::median(trainings),
                reached_median < 1e9 ? std::to_string(static_cast<int>(reached_median)).c_str() : "never",
                reached_count, options.repeats);
  }
  std::filesystem::remove_all(dir);
  if (options.json) std::cout << rows.dump(1) << "\n";
  return 0;
}
