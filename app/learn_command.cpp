// teamtune learn: the approach skill of the Mainz Rolling Brains team description,
// RoboCup 2005, §4, and the same learner on the agent's kick in the match simulator
// (docs/LEARNING.md).
//   learn approach  trains ReinforceGng and writes a policy file
//   learn evaluate  runs held-out episodes with a policy and the hand-coded controller
//   learn kick      trains ReinforceGng on the kick task, writes a kick policy
//   learn evaluate-kick  the kick task in the match simulator (learning/kick_evaluation.h):
//                   the agent's kick_to on starts measured in matches, still and rolling
//                   balls, vision noise x1 and x10, hand-coded and (with --policy) learned
// The first two run in learning/learning_run.h, database included; this file parses and prints.
#include <algorithm>
#include <chrono>
#include <memory>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/options.h"
#include "base/files.h"
#include "base/text.h"
#include "agent/kick_policy.h"
#include "learning/kick_evaluation.h"
#include "learning/kick_learning.h"
#include "learning/learning_run.h"

namespace teamtune::app {
namespace {

// The flags of each subcommand: the library's options, and where the results go.
struct ApproachOptions {
  learning::TrainOptions train;
  std::string database;
  bool json = false;
};

struct EvaluateOptions {
  learning::EvaluateOptions evaluate;
  std::string database;
  bool json = false;
};

struct KickOptions {
  learning::KickTrainOptions train;
  std::string database;
  bool json = false;
};

struct EvaluateKickOptions {
  std::string policy_path;
  int episodes = 200;
  std::uint64_t seed = 1;
  bool json = false;
};

std::optional<std::filesystem::path> database_path(const std::string& flag) {
  if (flag.empty()) return std::nullopt;
  return flag;
}

std::string percent(double rate) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * rate);
  return buffer;
}

// a line on stderr every tenth of the training
learning::TrainingProgress progress_lines(const learning::TrainOptions& options) {
  const int report_every = std::max(1, options.episodes / 10);
  return [report_every, episodes = options.episodes, recent_kicked = 0](const learning::EpisodeRecord& record) mutable {
    recent_kicked += record.outcome == learning::Outcome::kKicked ? 1 : 0;
    if ((record.episode + 1) % report_every != 0) return;
    std::cerr << "learn: " << record.episode + 1 << "/" << episodes << " episodes, "
              << percent(static_cast<double>(recent_kicked) / report_every) << " kicked in the last " << report_every
              << ", " << record.nodes << " nodes\n";
    recent_kicked = 0;
  };
}

void print_training(const ApproachOptions& options, const learning::TrainSummary& summary) {
  const learning::TrainOptions& train = options.train;
  if (options.json) {
    nlohmann::json result{{"episodes", train.episodes},
                          {"seed", train.seed},
                          {"noise", train.noise},
                          {"wall_seconds", summary.wall_seconds},
                          {"last_episodes", summary.last_episodes.to_json()},
                          {"nodes", summary.nodes},
                          {"max_nodes", summary.max_nodes},
                          {"edges", summary.edges},
                          {"policy", train.output}};
    if (!summary.database_run.empty()) result["database_run"] = summary.database_run;
    std::cout << result.dump(2) << '\n';
    return;
  }
  const learning::EvaluationSummary& last = summary.last_episodes;
  std::cout << "trained " << train.episodes << " episodes (seed " << train.seed << ", noise " << base::fixed_text(train.noise, 2)
            << ") in " << base::fixed_text(summary.wall_seconds, 1) << " s\n"
            << "  last " << last.episodes << " training episodes: " << percent(last.success_rate)
            << " kicked, mean time to kick " << base::fixed_text(last.mean_time_to_kick, 2) << " s\n"
            << "  GNG: " << summary.nodes << " nodes (bound " << summary.max_nodes << "), " << summary.edges
            << " edges\n"
            << "  policy written to " << train.output << '\n';
  if (!summary.database_run.empty()) {
    std::cout << "  stored as learning run '" << summary.database_run << "' in " << options.database << '\n';
  }
}

int run_approach(const ApproachOptions& options) {
  const learning::TrainingProgress progress = options.json ? learning::TrainingProgress{} : progress_lines(options.train);
  print_training(options, learning::train_and_store(options.train, database_path(options.database), progress));
  return kExitOk;
}

void print_row(const std::string& name, const learning::EvaluationSummary& s) {
  std::printf("  %-11s %6d  %7s  %8s s  %6s s  %8s deg  %10d  %9d\n", name.c_str(), s.kicked,
              percent(s.success_rate).c_str(), base::fixed_text(s.mean_time_to_kick, 2).c_str(),
              base::fixed_text(s.median_time_to_kick, 2).c_str(), base::fixed_text(s.mean_kick_error, 1).c_str(), s.time_limit,
              s.ball_left_region);
}

void print_evaluation_json(const learning::EvaluateOptions& options, const learning::EvaluationResult& result) {
  nlohmann::json json{{"episodes", options.episodes},
                      {"seed", options.seed},
                      {"noise", options.noise},
                      {"hand_coded", result.hand_coded.to_json()}};
  if (result.policy) {
    json["learned"] = result.learned->to_json();
    json["nodes"] = result.policy->nodes;
    json["max_nodes"] = result.policy->max_nodes;
    json["training_episodes"] = result.policy->training_episodes;
  }
  std::cout << json.dump(2) << '\n';
}

void print_evaluation_table(const learning::EvaluateOptions& options, const learning::EvaluationResult& result) {
  std::cout << options.episodes << " held-out episodes (seed " << options.seed << ", noise " << base::fixed_text(options.noise, 2)
            << ")\n";
  std::printf("  %-11s %6s  %7s  %10s  %8s  %12s  %10s  %9s\n", "controller", "kicked", "success", "mean time",
              "median", "kick error", "time limit", "ball left");
  if (result.learned) print_row("learned", *result.learned);
  print_row("hand-coded", result.hand_coded);
  if (const auto& policy = result.policy) {
    std::cout << "  policy: " << policy->training_episodes << " training episodes (seed " << policy->training_seed
              << "), GNG " << policy->nodes << " nodes (bound " << policy->max_nodes << ")\n";
  }
  if (!options.plot_path.empty()) std::cout << "  trajectories drawn to " << options.plot_path << '\n';
  std::fflush(stdout);
}

int run_evaluate(const EvaluateOptions& options) {
  const learning::EvaluationResult result =
      learning::evaluate_and_store(options.evaluate, database_path(options.database));
  if (options.json) {
    print_evaluation_json(options.evaluate, result);
  } else {
    print_evaluation_table(options.evaluate, result);
  }
  return kExitOk;
}

int run_kick(const KickOptions& options) {
  const learning::KickTrainOptions& train = options.train;
  const int report_every = std::max(1, train.episodes / 10);
  int recent_kicked = 0;
  double recent_seconds = 0;
  const learning::KickTrainingProgress progress = [&](const learning::KickTrainingEpisode& episode) {
    if (episode.outcome == learning::KickOutcome::kKicked) {
      ++recent_kicked;
      recent_seconds += episode.seconds;
    }
    if ((episode.episode + 1) % report_every != 0) return;
    if (!options.json) {
      std::cerr << "learn: " << episode.episode + 1 << "/" << train.episodes << " episodes, "
                << percent(static_cast<double>(recent_kicked) / report_every) << " kicked in the last " << report_every
                << " (mean " << base::fixed_text(recent_kicked > 0 ? recent_seconds / recent_kicked : 0, 2) << " s), "
                << episode.nodes << " nodes\n";
    }
    recent_kicked = 0;
    recent_seconds = 0;
  };
  const learning::KickTrainSummary summary =
      learning::train_kick_and_store(train, database_path(options.database), progress);
  const learning::KickSummary& last = summary.last_episodes;
  if (options.json) {
    nlohmann::json result{{"episodes", train.episodes},
                          {"seed", train.seed},
                          {"noise", train.noise},
                          {"wall_seconds", summary.wall_seconds},
                          {"last_episodes", last.to_json()},
                          {"nodes", summary.nodes},
                          {"max_nodes", summary.max_nodes},
                          {"policy", train.output}};
    if (!summary.database_run.empty()) result["database_run"] = summary.database_run;
    std::cout << result.dump(2) << '\n';
    return kExitOk;
  }
  std::cout << "trained " << train.episodes << " episodes of the kick task (seed " << train.seed << ", noise x"
            << base::fixed_text(train.noise, 2) << ") in " << base::fixed_text(summary.wall_seconds, 1) << " s\n"
            << "  last " << last.episodes << " training episodes (exploring): " << percent(last.success_rate)
            << " kicked, mean time to kick " << base::fixed_text(last.mean_time_to_kick, 2) << " s\n"
            << "  GNG: " << summary.nodes << " nodes (bound " << summary.max_nodes << ")\n"
            << "  kick policy written to " << train.output << '\n';
  if (!train.curve_path.empty()) std::cout << "  learning curve drawn to " << train.curve_path << '\n';
  if (!summary.database_run.empty()) {
    std::cout << "  stored as learning run '" << summary.database_run << "' in " << options.database << '\n';
  }
  return kExitOk;
}

int run_evaluate_kick(const EvaluateKickOptions& options) {
  std::shared_ptr<const agent::KickPolicy> policy;
  if (!options.policy_path.empty()) {
    policy = std::make_shared<const agent::KickPolicy>(agent::read_kick_policy_file(options.policy_path));
  }
  const learning::KickEvaluationProgress progress = [&options](const learning::KickEvaluationRow& row) {
    if (options.json) return;
    std::cerr << "learn: kick task, " << row.ball() << " ball, noise x" << row.noise << ": " << options.episodes
              << " episodes\n";
  };
  const std::vector<learning::KickEvaluationRow> rows =
      learning::evaluate_kick_rows(policy, options.seed, options.episodes, progress);
  if (options.json) {
    nlohmann::json json{{"episodes", options.episodes}, {"seed", options.seed}, {"rows", nlohmann::json::array()}};
    for (const learning::KickEvaluationRow& row : rows) json["rows"].push_back(row.to_json());
    std::cout << json.dump(2) << '\n';
    return kExitOk;
  }
  std::cout << options.episodes << " held-out starts of the kick task (seed " << options.seed << ")"
            << (policy ? ", the learned approach and the hand-coded kick_to" : ", the hand-coded kick_to") << "\n";
  std::printf("  %-8s %5s  %-10s  %7s  %9s  %10s  %8s  %11s  %10s  %8s\n", "ball", "noise", "approach", "kicked",
              "success", "mean time", "median", "misdirected", "on target", "ball out");
  const auto print = [](const learning::KickEvaluationRow& row, const char* approach, const learning::KickSummary& s) {
    std::printf("  %-8s %5s  %-10s  %7d  %9s  %8s s  %6s s  %11d  %10s  %8d\n", row.ball(),
                ("x" + base::fixed_text(row.noise, 0)).c_str(), approach, s.kicked, percent(s.success_rate).c_str(),
                base::fixed_text(s.mean_time_to_kick, 2).c_str(), base::fixed_text(s.median_time_to_kick, 2).c_str(),
                s.misdirected, percent(s.on_target_rate).c_str(), s.ball_out);
  };
  for (const learning::KickEvaluationRow& row : rows) {
    if (row.learned) print(row, "learned", *row.learned);
    print(row, "hand-coded", row.hand_coded);
  }
  // the first row is the still ball at noise x1
  std::cout << "  floor on the still-ball starts kicked at noise x1 (a perfect player: first command at 0.4 s, the\n"
            << "  shortest way to the kick spot at top speed, no braking, no lining up): hand-coded's "
            << base::fixed_text(*rows[0].hand_coded_floor, 2) << " s";
  if (rows[0].learned_floor) std::cout << ", learned's " << base::fixed_text(*rows[0].learned_floor, 2) << " s";
  std::cout << '\n';
  return kExitOk;
}

// What a training leaves besides its policy, alike for both tasks: the curve and the
// learning run in a database (named <task>-seed<S>-episodes<N>-noise<X> by default).
void add_training_outputs(CLI::App& sub, std::string& curve_path, int& curve_window, std::string& database,
                          std::string& run_name, const std::string& task) {
  sub.add_option("--curve", curve_path, "Draw the learning curve to this PNG");
  sub.add_option("--curve-window", curve_window, "Training episodes per point of the curve")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  sub.add_option("--db", database, "Store the learning run and every training episode in this database");
  sub.add_option("--run-name", run_name,
                 "Name of the learning run in the database (default " + task + "-seed<S>-episodes<N>-noise<X>)");
}

void setup_approach(CLI::App& sub, ApproachOptions& all) {
  learning::TrainOptions& options = all.train;
  bounded(sub.add_option("--episodes", options.episodes, "Training episodes"), kEpisodeCount)->capture_default_str();
  sub.add_option("--seed", options.seed, "Run seed (the same seed gives a bit-identical policy)")
      ->check(kSeed)
      ->capture_default_str();
  sub.add_option("--noise", options.noise, "Observation and wheel noise level: 0 exact, 1 a 2005 world model's")
      ->capture_default_str();
  sub.add_option("--config", options.config_path,
                 "JSON {\"task\": {...}, \"learner\": {...}} overriding the defaults (docs/LEARNING.md)");
  sub.add_option("-o,--output", options.output, "Write the policy (JSON, docs/FILE-FORMATS.md) to this file")
      ->required();
  add_training_outputs(sub, options.curve_path, options.curve_window, all.database, options.run_name, "approach");
  sub.add_flag("--json", all.json, "Print the summary as JSON");
}

void setup_evaluate(CLI::App& sub, EvaluateOptions& all) {
  learning::EvaluateOptions& options = all.evaluate;
  sub.add_option("--policy", options.policy_path, "Policy file from `learn approach` (without it: only the hand-coded controller)");
  bounded(sub.add_option("--episodes", options.episodes, "Held-out episodes"), kEpisodeCount)->capture_default_str();
  sub.add_option("--seed", options.seed, "Seed of the held-out episodes (a stream training never uses)")
      ->check(kSeed)
      ->capture_default_str();
  sub.add_option("--noise", options.noise, "Observation and wheel noise level: 0 exact, 1 a 2005 world model's")
      ->capture_default_str();
  sub.add_option("--plot", options.plot_path,
                 "Draw four sample trajectories (the ball rolling up, right, down, left; Fig. 2b of the "
                 "Mainz Rolling Brains 2005 team description) of the policy and of the hand-coded controller to this PNG");
  sub.add_option("--db", all.database, "Store the policy's evaluation episodes with its learning run in this database");
  sub.add_flag("--json", all.json, "Print the results as JSON");
}

void setup_kick(CLI::App& sub, KickOptions& all) {
  learning::KickTrainOptions& options = all.train;
  bounded(sub.add_option("--episodes", options.episodes, "Training episodes"), kEpisodeCount)->capture_default_str();
  sub.add_option("--seed", options.seed, "Run seed (the same seed gives a bit-identical policy)")
      ->check(kSeed)
      ->capture_default_str();
  sub.add_option("--noise", options.noise, "Vision noise multiplier of the training episodes: 0 exact, 1 default, 10 harsh")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  sub.add_option("-o,--output", options.output, "Write the kick policy (JSON, docs/FILE-FORMATS.md) to this file")
      ->required();
  add_training_outputs(sub, options.curve_path, options.curve_window, all.database, options.run_name, "kick");
  sub.add_flag("--json", all.json, "Print the summary as JSON");
}

void setup_evaluate_kick(CLI::App& sub, EvaluateKickOptions& options) {
  sub.add_option("--policy", options.policy_path,
                 "Kick policy file from `learn kick` (without it: only the hand-coded kick_to)");
  bounded(sub.add_option("--episodes", options.episodes, "Held-out starts per row"), kEpisodeCount)->capture_default_str();
  sub.add_option("--seed", options.seed, "Seed of the held-out starts and of their matches' noise")
      ->check(kSeed)
      ->capture_default_str();
  sub.add_flag("--json", options.json, "Print the results as JSON");
}

}  // namespace

Command learn_command() {
  return {"learn",
          "Learn the approach to a moving ball, and kick_to's approach in the match simulator (REINFORCE + Growing "
          "Neural Gas), and evaluate them",
          [](CLI::App& sub) -> std::function<int()> {
            sub.require_subcommand(1);
            auto approach = std::make_shared<ApproachOptions>();
            auto evaluate = std::make_shared<EvaluateOptions>();
            auto chosen = std::make_shared<std::function<int()>>();
            CLI::App* approach_app = sub.add_subcommand("approach", "Train ReinforceGng on the approach task, write the policy");
            setup_approach(*approach_app, *approach);
            approach_app->final_callback([chosen, approach] { *chosen = [approach] { return run_approach(*approach); }; });
            CLI::App* evaluate_app =
                sub.add_subcommand("evaluate", "Held-out episodes: a policy side by side with the hand-coded controller");
            setup_evaluate(*evaluate_app, *evaluate);
            evaluate_app->final_callback([chosen, evaluate] { *chosen = [evaluate] { return run_evaluate(*evaluate); }; });
            auto kick = std::make_shared<KickOptions>();
            CLI::App* kick_app = sub.add_subcommand(
                "kick", "Train ReinforceGng on the kick task in the match simulator, write the kick policy");
            setup_kick(*kick_app, *kick);
            kick_app->final_callback([chosen, kick] { *chosen = [kick] { return run_kick(*kick); }; });
            auto evaluate_kick = std::make_shared<EvaluateKickOptions>();
            CLI::App* evaluate_kick_app = sub.add_subcommand(
                "evaluate-kick",
                "The kick task in the match simulator: the agent's kick_to on starts measured in matches (still and "
                "rolling balls, vision noise x1 and x10)");
            setup_evaluate_kick(*evaluate_kick_app, *evaluate_kick);
            evaluate_kick_app->final_callback(
                [chosen, evaluate_kick] { *chosen = [evaluate_kick] { return run_evaluate_kick(*evaluate_kick); }; });
            return [chosen] { return *chosen ? (*chosen)() : kExitBadInput; };
          }};
}

}  // namespace teamtune::app
