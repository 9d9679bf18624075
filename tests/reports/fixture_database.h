// Fixture trial databases for the report tests and the report benchmark, written through
// db::Writer like the tuner writes them, with the run configs tuner::RunConfig writes (so
// the report reads them through the tuner's parser, as it reads real runs): a finished run
// that climbs towards a hidden optimum of a few weights (so convergence, importance and
// held-out validation have something to show), and an interrupted run whose name is an XSS
// attempt. Everything is a pure function of the options (SplitMix64, no std distributions).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agent/team.h"
#include "db/writer.h"
#include "evaluator/goal_functions.h"
#include "evaluator/situation.h"
#include "evaluator/weights.h"
#include "tests/db/sample_records.h"
#include "tuner/run_config.h"

namespace teamtune::reports::testing {

inline constexpr const char* kXssRunName = "<script>alert(1)</script>";

struct FixtureOptions {
  int trials = 80;              // of the first run, "overnight"
  int second_trials = 50;       // of the XSS-named run; 0: no second run
  int matches = 16;             // per trial
  int validation_matches = 24;  // per validation of the first run
};

class Gaussian {
 public:
  explicit Gaussian(std::uint64_t seed) : random_(seed) {}
  // Box-Muller on SplitMix64 uniforms
  double next() {
    const double u = 1.0 - random_.uniform();
    const double v = random_.uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
  double uniform() { return random_.uniform(); }
  int below(int n) { return random_.below(n); }
  std::uint64_t bits() { return random_.next(); }

 private:
  db::sample::SplitMix64 random_;
};

inline std::vector<std::pair<std::string, std::string>> fixture_parameters() {
  std::vector<std::pair<std::string, std::string>> names;
  for (int s = 0; s < evaluator::kSituationCount; ++s) {
    for (int g = 0; g < evaluator::kGoalCount; ++g) {
      names.emplace_back(evaluator::situation_name(static_cast<evaluator::TacticalSituation>(s)),
                         evaluator::goal_name(static_cast<evaluator::GoalId>(g)));
    }
  }
  return names;
}

inline std::vector<double> default_values() {
  std::vector<double> values;
  for (int s = 0; s < evaluator::kSituationCount; ++s) {
    for (int g = 0; g < evaluator::kGoalCount; ++g) {
      const double w = evaluator::Weights::defaults().get(static_cast<evaluator::TacticalSituation>(s),
                                                          static_cast<evaluator::GoalId>(g));
      values.push_back(std::clamp(w, 0.0, 1.0));
    }
  }
  return values;
}

// the hidden landscape: a few weights matter, the rest barely
inline double true_objective(const std::vector<double>& w) {
  static const int kImportant[] = {4, 14, 24, 27, 52, 61, 73, 98};
  static const double kTarget[] = {0.9, 0.1, 0.8, 0.2, 0.95, 0.7, 0.05, 0.6};
  double value = 0.5;
  for (int k = 0; k < 8; ++k) {
    const double d = w[static_cast<std::size_t>(kImportant[k])] - kTarget[k];
    value -= 0.25 * (1.0 + 0.3 * k) * d * d;
  }
  return value;
}

// a stats object shaped like MatchResult::to_json()["stats"] (docs/FILE-FORMATS.md)
inline std::string fixture_stats(Gaussian& random, db::Side side, double strength) {
  auto team = [&random](double possession, double skill, bool decision_layer) {
    nlohmann::json t{{"kicks", 20 + random.below(30)},
                     {"passes_attempted", 8 + random.below(14)},
                     {"passes_completed", std::max(0, static_cast<int>(std::lround(7 + 3 * skill + 2 * random.next())))},
                     {"shots", std::max(0, static_cast<int>(std::lround(4 + 2 * skill + 1.5 * random.next())))},
                     {"outs", random.below(6)},
                     {"possession", possession},
                     {"decisions", decision_layer ? 6000 : 0},
                     {"team_agreement", nullptr},
                     {"oracle_agreement", nullptr}};
    if (decision_layer) {
      t["team_agreement"] = std::clamp(0.5 + 0.1 * skill + 0.05 * random.next(), 0.0, 1.0);
      t["oracle_agreement"] = std::clamp(0.88 + 0.03 * skill + 0.02 * random.next(), 0.0, 1.0);
    }
    return t;
  };
  const double possession = std::clamp(0.55 + 0.1 * strength + 0.06 * random.next(), 0.05, 0.95);
  const bool left = side == db::Side::kLeft;
  nlohmann::json stats{{"kick_ins", random.below(8)},
                       {"corner_kicks", random.below(4)},
                       {"goal_kicks", random.below(4)},
                       {"drop_balls", random.below(2)}};
  stats[left ? "left" : "right"] = team(possession, strength, true);
  stats[left ? "right" : "left"] = team(1 - possession, -strength, false);
  return stats.dump();
}

inline db::MatchRow fixture_match(Gaussian& random, int position, double strength, std::uint64_t first_seed) {
  db::MatchRow match;
  match.seed = first_seed + static_cast<std::uint64_t>((position - 1) / 4);
  match.opponent = (position - 1) / 2 % 2 == 0 ? "chaser" : "mrb";
  match.side = position % 2 == 1 ? db::Side::kLeft : db::Side::kRight;
  match.goals_for = std::max(0, static_cast<int>(std::lround(1.5 + 1.6 * strength + 1.1 * random.next())));
  match.goals_against = std::max(0, static_cast<int>(std::lround(1.2 - 0.6 * strength + 0.9 * random.next())));
  match.state_hash = random.bits();
  match.stats_json = fixture_stats(random, match.side, strength);
  match.wall_seconds = 0.3 + 0.1 * random.uniform();
  return match;
}

// mean goal difference and its standard error over the matches
inline void score(db::TrialRecord& record) {
  double sum = 0;
  double squares = 0;
  for (const db::MatchRow& m : record.matches) {
    const double d = m.goals_for - m.goals_against;
    sum += d;
    squares += d * d;
  }
  const double n = static_cast<double>(record.matches.size());
  record.objective = sum / n;
  if (n >= 2) record.standard_error = std::sqrt(std::max(0.0, (squares - sum * sum / n) / (n - 1)) / n);
}

// the config of a run of every weight against chaser and mrb on the training seeds 1000, 1001,
// ... (fixture_match's plan: 2 opponents x 2 sides per seed) as `teamtune tune` would make it
inline tuner::RunConfig run_config(const std::string& algorithm, int matches, int validation_matches, int max_evals) {
  tuner::RunConfig config;
  config.algorithm = algorithm;
  config.seed = 7;
  config.matches = matches;
  config.opponents = {agent::parse_team_spec("chaser"), agent::parse_team_spec("mrb")};
  config.first_seed = 1000;
  config.validation_matches = validation_matches;
  config.validation_first_seed = 900000;
  config.match_config.referee.half_seconds = 60;
  config.stopping.max_evals = max_evals;
  config.stopping.max_time_seconds = 8 * 3600.0;
  config.check();
  return config;
}

struct WrittenRun {
  std::int64_t run_id = 0;
  std::int64_t best_trial_id = 0;   // the first trial with the highest objective
  std::vector<double> best_weights;  // in fixture_parameters() order
};

// One run: a (1+1) search from the default weights, like a local optimiser's trials.
inline WrittenRun write_run(db::Writer& writer, const std::string& name, const std::string& algorithm, int trials,
                            int matches, int validation_matches, std::uint64_t seed) {
  const tuner::RunConfig config = run_config(algorithm, matches, validation_matches, trials + 20);
  db::RunSpec spec;
  spec.name = name;
  spec.algorithm = config.algorithm;
  spec.seed = config.seed;
  spec.seeds = config.training_seeds();
  spec.config_json = config.to_json().dump();
  spec.git_commit = "0123456789abcdef0123456789abcdef01234567";
  const db::RunHandle run = writer.create_or_find_run(spec);
  writer.record_event(run.id, "started", "{}");
  const auto names = fixture_parameters();
  Gaussian random(seed);
  WrittenRun written;
  written.run_id = run.id;
  std::vector<double> best = default_values();
  double best_value = -1e9;
  for (int number = 1; number <= trials; ++number) {
    std::vector<double> w = best;
    if (number > 1) {
      const double step = 0.3 / std::sqrt(1.0 + number / 40.0);
      for (int k = 0; k < 3; ++k) {
        const std::size_t p = static_cast<std::size_t>(random.below(static_cast<int>(w.size())));
        w[p] = std::clamp(w[p] + step * random.next(), 0.0, 1.0);
      }
    }
    db::TrialRecord record;
    record.number = number;
    for (std::size_t p = 0; p < names.size(); ++p) record.params.push_back({names[p].first, names[p].second, w[p]});
    record.wall_seconds = 0.35 * matches;
    if (number % 37 == 0) {
      record.status = db::TrialStatus::kFailed;
      record.failure_reason = "worker 2 exited with signal 11 (twice)";
      writer.record_trial(run.id, record);
      continue;
    }
    const double strength = true_objective(w);
    for (int position = 1; position <= matches; ++position) {
      record.matches.push_back(fixture_match(random, position, strength, 1000));
    }
    score(record);
    const std::int64_t trial_id = writer.record_trial(run.id, record);
    if (*record.objective > best_value) {
      best_value = *record.objective;
      best = w;
      written.best_trial_id = trial_id;
    }
  }
  written.best_weights = best;
  return written;
}

inline void write_fixture_database(const std::filesystem::path& file, const FixtureOptions& options) {
  db::Writer writer(file, db::Durability::kProcessCrashSafe);
  const WrittenRun run = write_run(writer, "overnight", "LN_SBPLX", options.trials, options.matches, options.validation_matches, 11);
  // held-out validation of the best trial and of the default weights; held-out seeds are
  // a little harder than the training seeds the best trial was picked on
  Gaussian random(99);
  const std::pair<std::string, double> validations[] = {{"best", true_objective(run.best_weights) - 0.05},
                                                         {"default", true_objective(default_values()) - 0.05}};
  for (const auto& [label, strength] : validations) {
    db::ValidationRecord validation;
    validation.label = label;
    if (label == "best") {
      validation.trial_id = run.best_trial_id;
    } else {
      validation.weights_json = evaluator::Weights::defaults().to_json().dump();
    }
    db::TrialRecord scored;
    for (int position = 1; position <= options.validation_matches; ++position) {
      scored.matches.push_back(fixture_match(random, position, strength, 900000));
    }
    score(scored);
    validation.objective = *scored.objective;
    validation.standard_error = scored.standard_error;
    validation.matches = scored.matches;
    validation.wall_seconds = 0.35 * options.validation_matches;
    writer.record_validation(run.run_id, validation);
  }
  writer.record_event(run.run_id, "finished", R"({"reason": "max_evals"})");
  writer.set_run_status(run.run_id, db::RunStatus::kFinished);
  if (options.second_trials > 0) {
    const WrittenRun second = write_run(writer, kXssRunName, "GN_CRS2_LM", options.second_trials, options.matches, 0, 23);
    writer.record_event(second.run_id, "interrupted", R"({"signal": "SIGINT"})");
    writer.set_run_status(second.run_id, db::RunStatus::kInterrupted);
  }
}

}  // namespace teamtune::reports::testing
