// teamtune shots fit: fits the shot-quality model (expected goals) on the shot attempts
// of simulated matches and shows its calibration on held-out matches (docs/TUNING.md,
// "Expected goals").
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <span>

#include "app/command.h"
#include "app/options.h"
#include "app/tuner_support.h"
#include "base/field_error.h"
#include "base/files.h"
#include "base/text.h"
#include "execution/match_executor.h"
#include "measure/shot_fit.h"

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

// The fit's matches on the executor, their statistics back
measure::MatchPlayer player(execution::MatchExecutor& executor, const simcore::MatchConfig& config) {
  return [&executor, &config](std::span<const measure::FitMatch> matches) {
    std::vector<execution::MatchTask> tasks;
    for (const measure::FitMatch& match : matches) {
      execution::MatchTask task;
      task.seed = match.seed;
      task.left = match.left;
      task.right = match.right;
      task.label = match.label;
      tasks.push_back(std::move(task));
    }
    std::vector<nlohmann::json> stats;
    for (const execution::MatchOutcome& outcome : executor.play(config, tasks)) {
      if (!outcome.played) {
        throw base::Failure(outcome.failures.empty() ? tasks[stats.size()].label + ": not played" : outcome.failures.back());
      }
      stats.push_back(nlohmann::json::parse(outcome.played->stats_json));
    }
    return stats;
  };
}

measure::ShotsProgress progress(const std::string& what) {
  return [what](const measure::Shots& shots, std::size_t matches) {
    std::cerr << "shots: " << shots.matches << "/" << matches << " " << what << " matches, " << shots.attempts.size()
              << " shot attempts\n";
  };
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
  const std::vector<measure::Pairing> pairings = measure::parse_pairings(options.pairings);
  if (!options.output.empty()) base::check_writable(options.output, "shot-quality model");
  auto pool = options.executor.make_executor(config, cluster.get());
  std::cerr << "shots: playing " << options.matches * static_cast<int>(pairings.size()) << " fitting and "
            << options.held_out_matches * static_cast<int>(pairings.size()) << " held-out matches\n";
  const measure::MatchPlayer play = player(*pool, config);
  const measure::Shots fitting = measure::play_shots(
      measure::pairing_matches(pairings, options.matches, options.first_seed, "fitting"), play, progress("fitting"));
  const measure::Shots held_out =
      measure::play_shots(measure::pairing_matches(pairings, options.held_out_matches, options.held_out_first_seed, "held-out"),
                          play, progress("held-out"));
  const measure::ShotFit fit = measure::fit_shot_model(
      fitting, held_out,
      "teamtune shots fit --pairings " + options.pairings + " --matches " + std::to_string(options.matches) +
          " --first-seed " + std::to_string(options.first_seed) + " (" + std::to_string(fitting.matches) + " matches, " +
          base::exact_text(config.referee.half_seconds) + " s halves)");
  const measure::ShotQualityModel& model = fit.model;
  const std::vector<measure::CalibrationBin>& table = fit.calibration;
  if (!options.output.empty()) base::write_file_atomically(options.output, model.to_json().dump(2) + '\n');

  if (options.json) {
    nlohmann::json bins = nlohmann::json::array();
    for (const measure::CalibrationBin& bin : table) {
      bins.push_back({{"shots", bin.shots}, {"predicted", bin.predicted}, {"actual", bin.actual}, {"low", bin.low}, {"high", bin.high}});
    }
    std::cout << nlohmann::json{{"model", model.to_json()},
                                {"held_out", {{"matches", held_out.matches},
                                              {"shots", held_out.attempts.size()},
                                              {"goals", held_out.goals()},
                                              {"log_loss", fit.held_out.model},
                                              {"log_loss_base_rate", fit.held_out.base_rate},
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
              held_out.attempts.size(), held_out.goals(), held_out.matches, fit.held_out.model, fit.held_out.base_rate);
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
            bounded(fit->add_option("--matches", options->matches, "Fitting matches per pairing"), kMatchCount)
                ->capture_default_str();
            fit->add_option("--first-seed", options->first_seed, "First seed of the fitting matches")
                ->check(kSeed)
                ->capture_default_str();
            bounded(fit->add_option("--held-out-matches", options->held_out_matches, "Held-out matches per pairing"),
                    kMatchCount)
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
