// teamtune skills: the agent's world model and skills measured against simulator truth.
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/command.h"
#include "app/options.h"
#include "measure/skills_lab.h"
#include "base/files.h"
#include "simcore/match_record.h"

namespace teamtune::app {
namespace {

struct SkillsOptions {
  int matches = 2;
  double half_seconds = 300;
  int trials = 30;
  int intercept_trials = 50;
  std::uint64_t seed = 1;
  std::string calibrate_path;
  int calibration_seeds = 5;
  bool json = false;
};

int run_skills(const SkillsOptions& options) {
  if (!options.calibrate_path.empty()) {
    std::cerr << "skills: measuring the kick table (" << options.calibration_seeds << " kicks per entry)\n";
    base::write_file_atomically(options.calibrate_path, measure::calibrate_kicks(options.calibration_seeds).dump() + '\n');
    std::cerr << "skills: wrote " << options.calibrate_path << "\n";
    return kExitOk;
  }
  std::cerr << "skills: localisation and ball tracking over " << options.matches << " matches per noise level\n";
  const measure::LocalisationReport clean = measure::localisation(1.0, options.matches, options.half_seconds);
  const measure::LocalisationReport harsh = measure::localisation(10.0, options.matches, options.half_seconds);
  const measure::BallTrackingReport ball = measure::ball_tracking(1.0, options.matches, options.half_seconds);
  std::cerr << "skills: kick_to and intercept scenes\n";
  const measure::KickToReport still = measure::kick_to(options.trials, false, options.seed);
  const measure::KickToReport rolling = measure::kick_to(options.trials, true, options.seed + 1);
  const measure::InterceptReport intercept = measure::intercept(options.intercept_trials, options.seed + 2);
  auto share = [](int part, int whole) { return whole > 0 ? static_cast<double>(part) / whole : 0.0; };
  if (options.json) {
    std::cout << nlohmann::json{
                     {"localisation", {{"noise_1", {{"rms_m", clean.rms_error}, {"samples", clean.samples},
                                                     {"estimated_noise", clean.estimated_noise}}},
                                       {"noise_10", {{"rms_m", harsh.rms_error}, {"samples", harsh.samples},
                                                      {"estimated_noise", harsh.estimated_noise}}}}},
                     {"ball", {{"velocity_rms_m_per_s", ball.velocity_rms_error},
                               {"velocity_samples", ball.velocity_samples},
                               {"prediction_1s_median_m", ball.prediction_median_error},
                               {"prediction_samples", ball.prediction_samples}}},
                     {"kick_to_still", {{"trials", still.trials}, {"on_target", share(still.on_target, still.trials)},
                                        {"mean_time_to_kick_s", still.mean_time_to_kick}}},
                     {"kick_to_rolling", {{"trials", rolling.trials}, {"on_target", share(rolling.on_target, rolling.trials)},
                                          {"mean_time_to_kick_s", rolling.mean_time_to_kick}}},
                     {"intercept", {{"trials", intercept.trials}, {"success", share(intercept.intercepted, intercept.trials)},
                                    {"mean_time_s", intercept.mean_time}}}}
                     .dump(2)
              << '\n';
    return kExitOk;
  }
  std::cout << std::fixed << std::setprecision(3);
  auto row = [](const std::string& what, const std::string& value, const std::string& target) {
    std::cout << "  " << std::left << std::setw(46) << what << std::setw(22) << value << target << '\n';
  };
  auto num = [](double v, int precision, const std::string& unit) {
    std::ostringstream text;
    text << std::fixed << std::setprecision(precision) << v << unit;
    return text.str();
  };
  std::cout << "agent skills against simulator truth\n";
  row("measurement", "value", "target");
  row("localisation RMS, noise x1", num(clean.rms_error, 3, " m"), measure::kLocalisationTarget.text());
  row("localisation RMS, noise x10", num(harsh.rms_error, 3, " m"), measure::kHarshLocalisationTarget.text());
  row("estimated noise level at x1 / x10", num(clean.estimated_noise, 2, "") + " / " + num(harsh.estimated_noise, 2, ""), "");
  row("ball velocity RMS, >= 0.5 s after a touch", num(ball.velocity_rms_error, 3, " m/s"),
      measure::kBallVelocityTarget.text());
  row("ball position 1 s ahead, median error", num(ball.prediction_median_error, 3, " m"),
      measure::kBallPredictionTarget.text());
  row("kick_to, still ball, within 1.5 m", num(100 * share(still.on_target, still.trials), 0, " %") +
      " of " + std::to_string(still.trials), measure::kStillKickToTarget.text());
  row("kick_to, still ball, mean time to kick", num(still.mean_time_to_kick, 2, " s"), "");
  row("kick_to, rolling <= 3 m/s, within 1.5 m", num(100 * share(rolling.on_target, rolling.trials), 0, " %") +
      " of " + std::to_string(rolling.trials), measure::kRollingKickToTarget.text());
  row("kick_to, rolling, mean time to kick", num(rolling.mean_time_to_kick, 2, " s"), "");
  row("intercept, ball at <= 5 m/s within reach", num(100 * share(intercept.intercepted, intercept.trials), 0, " %") +
      " of " + std::to_string(intercept.trials), measure::kInterceptTarget.text());
  row("intercept, mean time", num(intercept.mean_time, 2, " s"), "");
  return kExitOk;
}

}  // namespace

Command skills_command() {
  return {"skills", "Measure the agent's world model and skills against simulator truth",
          [](CLI::App& sub) -> std::function<int()> {
            auto options = std::make_shared<SkillsOptions>();
            sub.add_option("--matches", options->matches, "Full matches per noise level for localisation and ball tracking")
                ->capture_default_str()
                ->check(CLI::Range(1, 1000));
            sub.add_option("--half-seconds", options->half_seconds, "Half length of those matches")
                ->capture_default_str()
                ->check(CLI::Range(1.0, 3600.0));
            sub.add_option("--trials", options->trials, "Scenes per kick_to measurement")
                ->capture_default_str()
                ->check(CLI::Range(1, 100000));
            sub.add_option("--intercept-trials", options->intercept_trials, "Scenes for the intercept measurement")
                ->capture_default_str()
                ->check(CLI::Range(1, 100000));
            sub.add_option("--seed", options->seed, "Seed of the random scenes")
                ->check(kSeed)
                ->capture_default_str();
            sub.add_option("--calibrate-kick", options->calibrate_path,
                           "Instead: measure the kick table and write it (agent/data/kick_calibration.json)");
            sub.add_option("--calibration-seeds", options->calibration_seeds, "Kicks per table entry")
                ->capture_default_str()
                ->check(CLI::Range(1, 1000));
            sub.add_flag("--json", options->json, "Print the measurements as JSON");
            return [options] { return run_skills(*options); };
          }};
}

}  // namespace teamtune::app
