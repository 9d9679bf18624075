// teamtune learn: the approach skill of the Mainz Rolling Brains team description,
// RoboCup 2005, §4 (docs/LEARNING.md).
//   learn approach  trains ReinforceGng and writes a policy file
//   learn evaluate  runs held-out episodes with a policy and the hand-coded controller
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/command.h"
#include "base/files.h"
#include "base/json_fields.h"
#include "db/reader.h"
#include "db/writer.h"
#include "learning/approach_learning.h"
#include "learning/hand_coded_controller.h"
#include "learning/plot.h"
#include "learning/policy_file.h"

namespace teamtune::app {
namespace {

using learning::Outcome;

constexpr const char* kAlgorithm = "reinforce-gng";

struct ApproachOptions {
  int episodes = 10000;
  std::uint64_t seed = 1;
  double noise = 0;
  std::string config_path;
  std::string output;
  std::string curve_path;
  int curve_window = 200;
  std::string database;
  std::string run_name;
  bool json = false;
};

struct EvaluateOptions {
  std::string policy_path;
  int episodes = 1000;
  std::uint64_t seed = 1;
  double noise = 0;
  std::string plot_path;
  std::string database;
  bool json = false;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string percent(double rate) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", 100.0 * rate);
  return buffer;
}

std::string fixed(double value, int digits) {
  std::ostringstream text;
  text.setf(std::ios::fixed);
  text.precision(digits);
  text << value;
  return text.str();
}

// --config: {"task": {...}, "learner": {...}}, both optional, over the defaults
void load_config(const std::string& path, learning::ApproachTaskConfig& task, learning::ApproachLearnerConfig& learner) {
  if (path.empty()) return;
  const nlohmann::json document = base::read_json_file(path, "the learning config file");
  base::JsonReader reader(document, path);
  reader.section("task", [&] { learning::bind_fields(reader, task); });
  reader.section("learner", [&] { learning::bind_fields(reader, learner); });
  reader.finish("unknown key (task, learner)");
  task.check(path, "task.");
  learner.check(path, "learner.");
}

// fails before a long training rather than after it
void check_writable(const std::string& path, const char* what) {
  const std::string probe_path = path + ".tmp";
  std::ofstream probe(probe_path, std::ios::app);
  if (!probe) throw std::invalid_argument(path + ": cannot write the " + what + " (is the directory there and writable?)");
  probe.close();
  std::remove(probe_path.c_str());
}

void check_noise(double noise) {
  if (!(noise >= 0) || !std::isfinite(noise)) {
    throw std::invalid_argument("--noise = " + std::to_string(noise) + ": must be >= 0");
  }
}

db::LearningEpisode database_episode(const learning::EpisodeRecord& record, db::EpisodePhase phase, int number,
                                     int trained_episodes, double noise) {
  db::LearningEpisode episode;
  episode.phase = phase;
  episode.number = number;
  episode.trained_episodes = trained_episodes;
  episode.seed = record.seed;
  episode.noise = noise;
  episode.total_reward = -record.cost;
  episode.success = record.outcome == Outcome::kKicked;
  episode.steps = record.decisions;
  if (episode.success) episode.time_to_kick = record.seconds;
  nlohmann::json stats{{"outcome", learning::outcome_name(record.outcome)}, {"seconds", record.seconds}};
  if (episode.success) stats["kick_error_deg"] = record.kick_error;
  if (phase == db::EpisodePhase::kTrain) stats["nodes"] = record.nodes;
  episode.stats_json = stats.dump();
  return episode;
}

int run_approach(const ApproachOptions& options) {
  check_noise(options.noise);
  learning::ApproachTaskConfig task;
  learning::ApproachLearnerConfig learner;
  load_config(options.config_path, task, learner);
  task.noise.level = options.noise;
  task.check("--noise");
  check_writable(options.output, "policy file");
  if (!options.curve_path.empty()) check_writable(options.curve_path, "learning curve");

  // the database first: a bad file or a name taken by another run fails before training
  std::optional<db::Writer> writer;
  std::int64_t run_id = 0;
  std::string run_name;
  if (!options.database.empty()) {
    run_name = options.run_name.empty() ? "approach-seed" + std::to_string(options.seed) + "-episodes" +
                                              std::to_string(options.episodes) + "-noise" + fixed(options.noise, 2)
                                        : options.run_name;
    writer.emplace(options.database);
    db::LearningRunSpec spec;
    spec.name = run_name;
    spec.algorithm = kAlgorithm;
    spec.seed = options.seed;
    spec.config_json =
        nlohmann::json{{"task", task.to_json()}, {"learner", learner.to_json()}, {"episodes", options.episodes}}.dump();
    const db::LearningRunHandle handle = writer->create_or_find_learning_run(spec);
    if (!handle.created) {
      throw std::invalid_argument(options.database + ": learning run '" + run_name +
                                  "' is already stored; give this run another --run-name");
    }
    run_id = handle.id;
  }

  const auto start = std::chrono::steady_clock::now();
  std::vector<db::LearningEpisode> pending;
  constexpr std::size_t kBatch = 1000;
  const int report_every = std::max(1, options.episodes / 10);
  int recent_kicked = 0;
  auto progress = [&](const learning::EpisodeRecord& record) {
    recent_kicked += record.outcome == Outcome::kKicked ? 1 : 0;
    if (writer) {
      pending.push_back(database_episode(record, db::EpisodePhase::kTrain, record.episode + 1, record.episode,
                                         options.noise));
      if (pending.size() >= kBatch) {
        writer->record_learning_episodes(run_id, pending);
        pending.clear();
      }
    }
    if ((record.episode + 1) % report_every == 0 && !options.json) {
      std::cerr << "learn: " << record.episode + 1 << "/" << options.episodes << " episodes, "
                << percent(static_cast<double>(recent_kicked) / report_every) << " kicked in the last "
                << report_every << ", " << record.nodes << " nodes\n";
      recent_kicked = 0;
    }
  };
  learning::TrainingRun run = [&] {
    try {
      learning::TrainingRun trained = learning::train_approach(task, learner, options.seed, options.episodes, progress);
      if (writer && !pending.empty()) writer->record_learning_episodes(run_id, pending);
      return trained;
    } catch (...) {
      if (writer) writer->set_learning_run_status(run_id, db::RunStatus::kFailed);
      throw;
    }
  }();
  const double wall = seconds_since(start);
  run.policy.database_run = run_name;
  learning::write_policy_file(options.output, run.policy);
  if (!options.curve_path.empty()) {
    learning::plot_learning_curve(options.curve_path, run.episodes, options.curve_window,
                                  "ReinforceGng learning the approach, seed " + std::to_string(options.seed) +
                                      ", noise " + fixed(options.noise, 2));
  }
  if (writer) writer->set_learning_run_status(run_id, db::RunStatus::kFinished);

  // the last tenth of training, as a summary of where it ended
  const std::size_t tail = std::max<std::size_t>(1, run.episodes.size() / 10);
  const std::vector<learning::EpisodeRecord> last(run.episodes.end() - static_cast<std::ptrdiff_t>(
                                                                          std::min(tail, run.episodes.size())),
                                                  run.episodes.end());
  const learning::EvaluationSummary summary = learning::summarise(last);
  const learning::GrowingNeuralGas& network = run.policy.network.network();
  if (options.json) {
    nlohmann::json result{{"episodes", options.episodes},
                          {"seed", options.seed},
                          {"noise", options.noise},
                          {"wall_seconds", wall},
                          {"last_episodes", summary.to_json()},
                          {"nodes", network.size()},
                          {"max_nodes", network.config().max_nodes},
                          {"edges", network.edges().size()},
                          {"policy", options.output}};
    if (!run_name.empty()) result["database_run"] = run_name;
    std::cout << result.dump(2) << '\n';
  } else {
    std::cout << "trained " << options.episodes << " episodes (seed " << options.seed << ", noise "
              << fixed(options.noise, 2) << ") in " << fixed(wall, 1) << " s\n"
              << "  last " << summary.episodes << " training episodes: " << percent(summary.success_rate)
              << " kicked, mean time to kick " << fixed(summary.mean_time_to_kick, 2) << " s\n"
              << "  GNG: " << network.size() << " nodes (bound " << network.config().max_nodes << "), "
              << network.edges().size() << " edges\n"
              << "  policy written to " << options.output << '\n';
    if (!run_name.empty()) std::cout << "  stored as learning run '" << run_name << "' in " << options.database << '\n';
  }
  return kExitOk;
}

void print_row(const std::string& name, const learning::EvaluationSummary& s) {
  std::printf("  %-11s %6d  %7s  %8s s  %6s s  %8s deg  %10d  %9d\n", name.c_str(), s.kicked,
              percent(s.success_rate).c_str(), fixed(s.mean_time_to_kick, 2).c_str(),
              fixed(s.median_time_to_kick, 2).c_str(), fixed(s.mean_kick_error, 1).c_str(), s.time_limit,
              s.ball_left_region);
}

int run_evaluate(const EvaluateOptions& options) {
  check_noise(options.noise);
  std::optional<learning::ApproachPolicy> policy;
  if (!options.policy_path.empty()) policy.emplace(learning::read_policy_file(options.policy_path));
  learning::ApproachTaskConfig task = policy ? policy->task : learning::ApproachTaskConfig{};
  task.noise.level = options.noise;
  task.check("--noise");
  if (!options.database.empty()) {
    if (!policy) throw std::invalid_argument("--db: needs --policy (the episodes are stored with its learning run)");
    if (policy->database_run.empty()) {
      throw std::invalid_argument(options.policy_path +
                                  ": training.database_run is missing: the policy was trained without --db");
    }
  }

  const learning::Controller hand_coded = [&task](const learning::Observation& observation) {
    return learning::hand_coded_action(observation, task);
  };
  std::vector<learning::EpisodeRecord> learned_records;
  if (policy) learned_records = learning::evaluate_controller(task, policy->greedy(), options.seed, options.episodes);
  const std::vector<learning::EpisodeRecord> hand_records =
      learning::evaluate_controller(task, hand_coded, options.seed, options.episodes);
  const learning::EvaluationSummary hand = learning::summarise(hand_records);

  if (!options.database.empty()) {
    std::optional<db::LearningRunSummary> stored;
    for (const db::LearningRunSummary& run : db::Reader(options.database).learning_runs()) {
      if (run.name == policy->database_run) stored = run;
    }
    if (!stored) {
      throw std::invalid_argument(options.database + ": learning run '" + policy->database_run +
                                  "' (the policy's training.database_run) is not stored there");
    }
    // numbered after the run's earlier evaluations (e.g. one without and one with noise)
    std::vector<db::LearningEpisode> episodes;
    for (const learning::EpisodeRecord& record : learned_records) {
      episodes.push_back(database_episode(record, db::EpisodePhase::kEval, stored->eval_episodes + record.episode + 1,
                                          policy->episodes, options.noise));
    }
    db::Writer(options.database).record_learning_episodes(stored->id, episodes);
  }

  if (!options.plot_path.empty()) {
    // the learned policy's four (team description Fig. 2b), above the hand-coded controller's
    std::vector<learning::TrajectoryPanel> panels;
    if (policy) panels = learning::figure_panels(task, policy->greedy(), "learned");
    for (learning::TrajectoryPanel& panel : learning::figure_panels(task, hand_coded, "hand-coded")) {
      panels.push_back(std::move(panel));
    }
    learning::plot_trajectories(options.plot_path, task, panels);
  }

  if (options.json) {
    nlohmann::json result{{"episodes", options.episodes},
                          {"seed", options.seed},
                          {"noise", options.noise},
                          {"hand_coded", hand.to_json()}};
    if (policy) {
      result["learned"] = learning::summarise(learned_records).to_json();
      result["nodes"] = policy->network.network().size();
      result["max_nodes"] = policy->network.network().config().max_nodes;
      result["training_episodes"] = policy->episodes;
    }
    std::cout << result.dump(2) << '\n';
    return kExitOk;
  }
  std::cout << options.episodes << " held-out episodes (seed " << options.seed << ", noise " << fixed(options.noise, 2)
            << ")\n";
  std::printf("  %-11s %6s  %7s  %10s  %8s  %12s  %10s  %9s\n", "controller", "kicked", "success", "mean time",
              "median", "kick error", "time limit", "ball left");
  if (policy) print_row("learned", learning::summarise(learned_records));
  print_row("hand-coded", hand);
  if (policy) {
    const learning::GrowingNeuralGas& network = policy->network.network();
    std::cout << "  policy: " << policy->episodes << " training episodes (seed " << policy->seed << "), GNG "
              << network.size() << " nodes (bound " << network.config().max_nodes << ")\n";
  }
  if (!options.plot_path.empty()) std::cout << "  trajectories drawn to " << options.plot_path << '\n';
  std::fflush(stdout);
  return kExitOk;
}

void setup_approach(CLI::App& sub, ApproachOptions& options) {
  sub.add_option("--episodes", options.episodes, "Training episodes")->capture_default_str()->check(CLI::Range(1, 100000000));
  sub.add_option("--seed", options.seed, "Run seed (the same seed gives a bit-identical policy)")->capture_default_str();
  sub.add_option("--noise", options.noise, "Observation and wheel noise level: 0 exact, 1 a 2005 world model's")
      ->capture_default_str();
  sub.add_option("--config", options.config_path,
                 "JSON {\"task\": {...}, \"learner\": {...}} overriding the defaults (docs/LEARNING.md)");
  sub.add_option("-o,--output", options.output, "Write the policy (JSON, docs/FILE-FORMATS.md) to this file")
      ->required();
  sub.add_option("--curve", options.curve_path, "Draw the learning curve to this PNG");
  sub.add_option("--curve-window", options.curve_window, "Training episodes per point of the curve")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000000));
  sub.add_option("--db", options.database, "Store the learning run and every training episode in this database");
  sub.add_option("--run-name", options.run_name,
                 "Name of the learning run in the database (default approach-seed<S>-episodes<N>-noise<X>)");
  sub.add_flag("--json", options.json, "Print the summary as JSON");
}

void setup_evaluate(CLI::App& sub, EvaluateOptions& options) {
  sub.add_option("--policy", options.policy_path, "Policy file from `learn approach` (without it: only the hand-coded controller)");
  sub.add_option("--episodes", options.episodes, "Held-out episodes")->capture_default_str()->check(CLI::Range(1, 100000000));
  sub.add_option("--seed", options.seed, "Seed of the held-out episodes (a stream training never uses)")
      ->capture_default_str();
  sub.add_option("--noise", options.noise, "Observation and wheel noise level: 0 exact, 1 a 2005 world model's")
      ->capture_default_str();
  sub.add_option("--plot", options.plot_path,
                 "Draw four sample trajectories (the ball rolling up, right, down, left; Fig. 2b of the "
                 "Mainz Rolling Brains 2005 team description) of the policy and of the hand-coded controller to this PNG");
  sub.add_option("--db", options.database, "Store the policy's evaluation episodes with its learning run in this database");
  sub.add_flag("--json", options.json, "Print the results as JSON");
}

}  // namespace

Command learn_command() {
  return {"learn", "Learn the approach to a moving ball (REINFORCE + Growing Neural Gas) and evaluate it",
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
            return [chosen] { return *chosen ? (*chosen)() : kExitBadInput; };
          }};
}

}  // namespace teamtune::app
