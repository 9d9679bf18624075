// teamtune shots fit: fits the shot-quality model (expected goals) on the shot attempts
// of simulated matches and shows its calibration on held-out matches (docs/TUNING.md,
// "Expected goals").
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <span>
#include <sstream>

#include "app/command.h"
#include "app/options.h"
#include "app/tuner_support.h"
#include "base/field_error.h"
#include "base/files.h"
#include "base/text.h"
#include "measure/shot_quality.h"
#include "execution/match_executor.h"

namespace teamtune::app {
namespace {

struct ShotsOptions {
  std::string pairings = "mrb:chaser,mrb:simple,mrb:mrb,simple:chaser";
  int matches = 200;                   // per pairing, both sides
  std::uint64_t first_seed = 1;
  int held_out_matches = 100;          // per pairing
  std::uint64_t held_out_first_seed = 1000001;
  MatchConfigOptions config;
  ExecutorOptions executor;
  std::string output;
  bool json = false;
};

struct Pairing {
  agent::TeamSpec first;
  agent::TeamSpec second;
};

std::vector<Pairing> parse_pairings(const std::string& text) {
  std::vector<Pairing> pairings;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    const std::size_t colon = item.find(':');
    if (colon == std::string::npos) throw base::field_error("", "--pairings", item, "must be TEAM:TEAM");
    try {
      pairings.push_back({agent::parse_team_spec(item.substr(0, colon)), agent::parse_team_spec(item.substr(colon + 1))});
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--pairings: " + std::string(e.what()));
    }
  }
  if (pairings.empty()) throw base::field_error("", "--pairings", text, "names no pairing");
  return pairings;
}

// `matches` per pairing from `first_seed` on, the two teams swapping sides every match
std::vector<execution::MatchTask> tasks_of(const std::vector<Pairing>& pairings, int matches, std::uint64_t first_seed,
                                       const std::string& what) {
  std::vector<execution::MatchTask> tasks;
  for (const Pairing& pairing : pairings) {
    for (int i = 0; i < matches; ++i) {
      const bool swapped = i % 2 == 1;
      execution::MatchTask task;
      task.seed = first_seed + static_cast<std::uint64_t>(i / 2);
      task.left = swapped ? pairing.second : pairing.first;
      task.right = swapped ? pairing.first : pairing.second;
      task.label = what + " match " + std::to_string(tasks.size() + 1) + " (seed " + std::to_string(task.seed) + ", " +
                   task.left.name + " vs " + task.right.name + ")";
      tasks.push_back(std::move(task));
    }
  }
  return tasks;
}

struct Shots {
  std::vector<simcore::ShotAttempt> attempts;
  int matches = 0;
};

// in chunks, so that the terminal hears how far it is
Shots play_shots(execution::MatchExecutor& executor, const simcore::MatchConfig& config,
                 const std::vector<execution::MatchTask>& tasks, const std::string& what) {
  constexpr std::size_t kChunk = 40;
  Shots shots;
  for (std::size_t from = 0; from < tasks.size(); from += kChunk) {
    const std::span<const execution::MatchTask> chunk(tasks.data() + from, std::min(kChunk, tasks.size() - from));
    const std::vector<execution::MatchOutcome> outcomes = executor.play(config, chunk);
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
      if (!outcomes[i].played) {
        throw base::Failure(outcomes[i].failures.empty() ? chunk[i].label + ": not played"
                                                         : outcomes[i].failures.back());
      }
      const nlohmann::json stats = nlohmann::json::parse(outcomes[i].played->stats_json);
      for (const simcore::ShotAttempt& shot : measure::shot_attempts_from_stats(stats, chunk[i].label)) {
        shots.attempts.push_back(shot);
      }
      ++shots.matches;
    }
    std::cerr << "shots: " << shots.matches << "/" << tasks.size() << " " << what << " matches, "
              << shots.attempts.size() << " shot attempts\n";
  }
  return shots;
}

int goals_of(const Shots& shots) {
  int goals = 0;
  for (const simcore::ShotAttempt& shot : shots.attempts) goals += shot.goal ? 1 : 0;
  return goals;
}

// mean log loss of the predictions, and of the constant base rate for comparison
std::pair<double, double> log_losses(const std::vector<double>& predicted, const std::vector<int>& goals, double rate) {
  double model = 0;
  double constant = 0;
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const double p = std::clamp(predicted[i], 1e-12, 1 - 1e-12);
    model -= goals[i] != 0 ? std::log(p) : std::log(1 - p);
    constant -= goals[i] != 0 ? std::log(rate) : std::log(1 - rate);
  }
  const auto n = static_cast<double>(goals.size());
  return {model / n, constant / n};
}

int run_fit(const ShotsOptions& options) {
  const std::unique_ptr<execution::MpiWorld> cluster = options.executor.join_cluster();
  if (cluster && !cluster->coordinator()) return cluster->serve();
  if (options.matches < 2) throw base::field_error("", "--matches", std::to_string(options.matches), "must be >= 2");
  if (options.held_out_matches < 2) {
    throw base::field_error("", "--held-out-matches", std::to_string(options.held_out_matches), "must be >= 2");
  }
  if (options.held_out_first_seed < options.first_seed + static_cast<std::uint64_t>(options.matches)) {
    throw base::field_error("", "--held-out-first-seed", std::to_string(options.held_out_first_seed),
                            "must come after the fitting seeds");
  }
  const simcore::MatchConfig config = options.config.load();
  const std::vector<Pairing> pairings = parse_pairings(options.pairings);
  if (!options.output.empty()) base::check_writable(options.output, "shot-quality model");
  auto pool = options.executor.make_executor(config, cluster.get());
  std::cerr << "shots: playing " << options.matches * static_cast<int>(pairings.size()) << " fitting and "
            << options.held_out_matches * static_cast<int>(pairings.size()) << " held-out matches\n";
  const Shots fitting =
      play_shots(*pool, config, tasks_of(pairings, options.matches, options.first_seed, "fitting"), "fitting");
  const Shots held_out = play_shots(
      *pool, config, tasks_of(pairings, options.held_out_matches, options.held_out_first_seed, "held-out"), "held-out");

  std::vector<measure::ShotFeatures> features;
  std::vector<int> goals;
  for (const simcore::ShotAttempt& shot : fitting.attempts) {
    features.push_back(measure::shot_features(shot));
    goals.push_back(shot.goal ? 1 : 0);
  }
  measure::ShotQualityModel model;
  model.coefficients = measure::fit_logistic(features, goals);
  model.shots = static_cast<int>(fitting.attempts.size());
  model.goals = goals_of(fitting);
  model.fitted_on = "teamtune shots fit --pairings " + options.pairings + " --matches " + std::to_string(options.matches) +
                    " --first-seed " + std::to_string(options.first_seed) + " (" + std::to_string(fitting.matches) +
                    " matches, " + base::exact_text(config.referee.half_seconds) + " s halves)";

  std::vector<double> predicted;
  std::vector<int> outcomes;
  for (const simcore::ShotAttempt& shot : held_out.attempts) {
    predicted.push_back(model.probability(shot));
    outcomes.push_back(shot.goal ? 1 : 0);
  }
  const std::vector<measure::CalibrationBin> table = measure::calibration(predicted, outcomes);
  const double rate = static_cast<double>(model.goals) / model.shots;
  const auto [model_loss, constant_loss] = log_losses(predicted, outcomes, rate);
  if (!options.output.empty()) base::write_file_atomically(options.output, model.to_json().dump(2) + '\n');

  if (options.json) {
    nlohmann::json bins = nlohmann::json::array();
    for (const measure::CalibrationBin& bin : table) {
      bins.push_back({{"shots", bin.shots}, {"predicted", bin.predicted}, {"actual", bin.actual}, {"low", bin.low}, {"high", bin.high}});
    }
    std::cout << nlohmann::json{{"model", model.to_json()},
                                {"held_out", {{"matches", held_out.matches},
                                              {"shots", held_out.attempts.size()},
                                              {"goals", goals_of(held_out)},
                                              {"log_loss", model_loss},
                                              {"log_loss_base_rate", constant_loss},
                                              {"calibration", bins}}}}
                     .dump(2)
              << '\n';
    return kExitOk;
  }
  std::printf("fitted on %d shot attempts (%d goals) of %d matches\n", model.shots, model.goals, fitting.matches);
  for (int i = 0; i < measure::kShotFeatureCount; ++i) {
    std::printf("  %-13s %+9.4f\n", measure::shot_feature_names()[static_cast<std::size_t>(i)],
                model.coefficients[static_cast<std::size_t>(i)]);
  }
  std::printf("held out: %zu shot attempts (%d goals) of %d matches; log loss %.4f (base rate %.4f)\n",
              held_out.attempts.size(), goals_of(held_out), held_out.matches, model_loss, constant_loss);
  std::printf("  decile  shots  predicted  actual\n");
  for (std::size_t b = 0; b < table.size(); ++b) {
    std::printf("  %6zu  %5d  %9.3f  %6.3f\n", b + 1, table[b].shots, table[b].predicted, table[b].actual);
  }
  if (!options.output.empty()) std::printf("model written to %s\n", options.output.c_str());
  return kExitOk;
}

}  // namespace

Command shots_command() {
  return {"shots", "Fit the shot-quality model (expected goals) on simulated shots and show its calibration",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<ShotsOptions>();
            CLI::App* fit = sub.add_subcommand("fit", "Play matches, fit the model on their shot attempts, "
                                                      "and show its calibration on held-out matches");
            fit->add_option("--pairings", options->pairings, "TEAM:TEAM,... played on both sides")->capture_default_str();
            fit->add_option("--matches", options->matches, "Fitting matches per pairing")->capture_default_str();
            fit->add_option("--first-seed", options->first_seed, "First seed of the fitting matches")
                ->check(kSeed)
                ->capture_default_str();
            fit->add_option("--held-out-matches", options->held_out_matches, "Held-out matches per pairing")
                ->capture_default_str();
            fit->add_option("--held-out-first-seed", options->held_out_first_seed, "First seed of the held-out matches")
                ->check(kSeed)
                ->capture_default_str();
            options->config.add_to(*fit);
            options->executor.add_to(*fit);
            fit->add_option("-o,--output", options->output, "Write the model (measure/data/shot_quality.json's format)");
            fit->add_flag("--json", options->json, "Print the model and the calibration as JSON");
            sub.require_subcommand(1);
            return [options, fit] { return fit->parsed() ? run_fit(*options) : kExitBadInput; };
          }};
}

}  // namespace teamtune::app
