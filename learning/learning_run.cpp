#include "learning/learning_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>
#include <vector>

#include "base/field_error.h"
#include "base/files.h"
#include "base/json_fields.h"
#include "base/text.h"
#include "db/reader.h"
#include "db/writer.h"
#include "learning/hand_coded_controller.h"
#include "learning/plot.h"
#include "learning/policy_file.h"

namespace teamtune::learning {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAlgorithm = "reinforce-gng";
constexpr const char* kKickAlgorithm = "reinforce-gng-kick";
constexpr int kCurveReferenceEpisodes = 1000;

// the task's noise.level, whose bound it shares (learning/approach_task.h)
void check_noise(double noise) {
  if (!(noise >= 0) || !std::isfinite(noise)) {
    throw base::field_error("", "--noise", base::exact_text(noise), "must be >= 0");
  }
  if (noise > 100) throw base::field_error("", "--noise", base::exact_text(noise), "must be at most 100");
}

// The one check of a command's files (base/files.h), before anything is read or written:
// no output may be an input (the database with its -wal and -shm) or another output.
void check_files(const std::vector<base::OutputFile>& outputs, std::vector<base::InputFile> inputs,
                 const std::optional<fs::path>& database) {
  if (database) {
    const std::vector<base::InputFile> files = base::database_inputs(*database, "--db");
    inputs.insert(inputs.end(), files.begin(), files.end());
  }
  base::check_command_files(outputs, inputs);
}

// fails before a long training rather than after it
struct TrainingSetup {
  ApproachTaskConfig task;
  ApproachLearnerConfig learner;
};

// The defaults, under the config file ({"task": {...}, "learner": {...}}, both
// optional), under the options.
TrainingSetup training_setup(const TrainOptions& options) {
  check_noise(options.noise);
  TrainingSetup setup;
  if (!options.config_path.empty()) {
    const std::string& path = options.config_path;
    const nlohmann::json document = base::read_json_file(path, "the learning config file");
    base::JsonReader reader(document, path);
    reader.section("task", [&] { bind_fields(reader, setup.task); });
    reader.section("learner", [&] { bind_fields(reader, setup.learner); });
    reader.finish("unknown key (task, learner)");
    setup.task.check(path, "task.");
    setup.learner.check(path, "learner.");
  }
  setup.task.noise.level = options.noise;
  setup.task.check("--noise");
  base::check_writable(options.output, "policy file");
  if (!options.curve_path.empty()) base::check_writable(options.curve_path, "learning curve");
  return setup;
}

db::LearningEpisode database_episode(const EpisodeRecord& record, db::EpisodePhase phase, int number,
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
  nlohmann::json stats{{"outcome", outcome_name(record.outcome)}, {"seconds", record.seconds}};
  if (episode.success) stats["kick_error_deg"] = record.kick_error;
  if (phase == db::EpisodePhase::kTrain) stats["nodes"] = record.nodes;
  episode.stats_json = stats.dump();
  return episode;
}

// A new learning run in the database and its training episodes as they come: queued and
// written 1 000 per transaction (a commit per episode would dominate short episodes).
class TrainingStore {
 public:
  // A name already stored is refused: this run's episodes must not join another's.
  TrainingStore(const fs::path& database, const db::LearningRunSpec& spec) : writer_(database) {
    const db::LearningRunHandle handle = writer_.create_or_find_learning_run(spec);
    if (!handle.created) {
      throw std::invalid_argument(database.string() + ": learning run '" + spec.name +
                                  "' is already stored; give this run another --run-name");
    }
    run_id_ = handle.id;
  }

  void add(const EpisodeRecord& record, double noise) {
    add(database_episode(record, db::EpisodePhase::kTrain, record.episode + 1, record.episode, noise));
  }
  void add(db::LearningEpisode episode) {
    pending_.push_back(std::move(episode));
    if (pending_.size() >= kBatch) flush();
  }
  void flush() {
    if (pending_.empty()) return;
    writer_.record_learning_episodes(run_id_, pending_);
    pending_.clear();
  }
  void set_status(db::RunStatus status) { writer_.set_learning_run_status(run_id_, status); }

 private:
  static constexpr std::size_t kBatch = 1000;
  db::Writer writer_;
  std::int64_t run_id_ = 0;
  std::vector<db::LearningEpisode> pending_;
};

// --run-name, or <task>-seed<S>-episodes<N>-noise<X>
std::string run_name_or_default(const std::string& given, const std::string& task, std::uint64_t seed, int episodes,
                                double noise) {
  if (!given.empty()) return given;
  return task + "-seed" + std::to_string(seed) + "-episodes" + std::to_string(episodes) + "-noise" +
         base::fixed_text(noise, 2);
}

db::LearningRunSpec learning_run_spec(const TrainOptions& options, const TrainingSetup& setup) {
  db::LearningRunSpec spec;
  spec.name = run_name_or_default(options.run_name, "approach", options.seed, options.episodes, options.noise);
  spec.algorithm = kAlgorithm;
  spec.seed = options.seed;
  spec.config_json = nlohmann::json{
      {"task", setup.task.to_json()}, {"learner", setup.learner.to_json()}, {"episodes", options.episodes}}.dump();
  return spec;
}

TrainingRun train_storing(const TrainOptions& options, const TrainingSetup& setup, std::optional<TrainingStore>& store,
                          const TrainingProgress& progress) {
  const auto each = [&](const EpisodeRecord& record) {
    if (store) store->add(record, options.noise);
    if (progress) progress(record);
  };
  try {
    TrainingRun trained = train_approach(setup.task, setup.learner, options.seed, options.episodes, each);
    if (store) store->flush();
    return trained;
  } catch (...) {
    if (store) store->set_status(db::RunStatus::kFailed);
    throw;
  }
}

TrainSummary training_summary(const TrainingRun& run) {
  const std::size_t tail = std::min(std::max<std::size_t>(1, run.episodes.size() / 10), run.episodes.size());
  const std::vector<EpisodeRecord> last(run.episodes.end() - static_cast<std::ptrdiff_t>(tail), run.episodes.end());
  const gng::GrowingNeuralGas& network = run.policy.network.network();
  TrainSummary summary;
  summary.last_episodes = summarise(last);
  summary.nodes = network.size();
  summary.max_nodes = network.config().max_nodes;
  summary.edges = network.edges().size();
  return summary;
}

// `database` needs a policy that knows its learning run
void check_storable(const EvaluateOptions& options, const std::optional<ApproachPolicy>& policy) {
  if (!policy) throw base::field_error("", "--db", "needs --policy (the episodes are stored with its learning run)");
  if (policy->database_run.empty()) {
    throw std::invalid_argument(options.policy_path +
                                ": training.database_run is missing: the policy was trained without --db");
  }
}

void store_evaluation(const fs::path& database, const ApproachPolicy& policy,
                      const std::vector<EpisodeRecord>& records, double noise) {
  std::optional<db::LearningRunSummary> stored;
  for (const db::LearningRunSummary& run : db::Reader(database).learning_runs()) {
    if (run.name == policy.database_run) stored = run;
  }
  if (!stored) {
    throw std::invalid_argument(database.string() + ": learning run '" + policy.database_run +
                                "' (the policy's training.database_run) is not stored there");
  }
  // numbered after the run's earlier evaluations (e.g. one without and one with noise)
  std::vector<db::LearningEpisode> episodes;
  for (const EpisodeRecord& record : records) {
    episodes.push_back(database_episode(record, db::EpisodePhase::kEval, stored->eval_episodes + record.episode + 1,
                                        policy.episodes, noise));
  }
  db::Writer(database).record_learning_episodes(stored->id, episodes);
}

// the learned policy's four (team description Fig. 2b), above the hand-coded controller's
void plot_evaluation(const std::string& path, const ApproachTaskConfig& task,
                     const std::optional<ApproachPolicy>& policy, const Controller& hand_coded) {
  std::vector<TrajectoryPanel> panels;
  if (policy) panels = figure_panels(task, policy->greedy(), "learned");
  for (TrajectoryPanel& panel : figure_panels(task, hand_coded, "hand-coded")) panels.push_back(std::move(panel));
  plot_trajectories(path, task, panels);
}

db::LearningEpisode kick_database_episode(const KickTrainingEpisode& record, double noise) {
  db::LearningEpisode episode;
  episode.phase = db::EpisodePhase::kTrain;
  episode.number = record.episode + 1;
  episode.trained_episodes = record.episode;
  episode.seed = record.seed;
  episode.noise = noise;
  episode.total_reward = -record.cost;
  episode.success = record.outcome == KickOutcome::kKicked;
  episode.steps = record.decisions;
  if (episode.success) episode.time_to_kick = record.seconds;
  episode.stats_json =
      nlohmann::json{{"outcome", kick_outcome_name(record.outcome)}, {"seconds", record.seconds}, {"nodes", record.nodes}}
          .dump();
  return episode;
}

}  // namespace

KickTrainSummary train_kick_and_store(const KickTrainOptions& options, const std::optional<fs::path>& database,
                                      const KickTrainingProgress& progress) {
  check_files({{options.output, "-o"}, {options.curve_path, "--curve"}}, {}, database);
  check_noise(options.noise);
  KickTaskConfig task;
  task.noise = options.noise;
  task.still_share = options.still_share;
  const KickLearnerConfig learner;
  base::check_writable(options.output, "kick policy file");
  if (!options.curve_path.empty()) base::check_writable(options.curve_path, "learning curve");
  std::optional<TrainingStore> store;
  db::LearningRunSpec spec;
  if (database) {
    spec.name = run_name_or_default(options.run_name, "kick", options.seed, options.episodes, options.noise);
    spec.algorithm = kKickAlgorithm;
    spec.seed = options.seed;
    spec.config_json =
        nlohmann::json{{"task", task.to_json()}, {"learner", learner.to_json()}, {"episodes", options.episodes}}.dump();
    store.emplace(*database, spec);
  }

  const auto start = std::chrono::steady_clock::now();
  std::optional<KickTraining> trained;
  try {
    trained = train_kick(task, learner, options.seed, options.episodes, [&](const KickTrainingEpisode& episode) {
      if (store) store->add(kick_database_episode(episode, options.noise));
      if (progress) progress(episode);
    });
    if (store) store->flush();
  } catch (...) {
    if (store) store->set_status(db::RunStatus::kFailed);
    throw;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  KickTraining& training = *trained;
  if (store) training.policy.training["database_run"] = spec.name;
  agent::write_kick_policy_file(options.output, training.policy);
  if (!options.curve_path.empty()) {
    std::vector<CurveEpisode> curve;
    curve.reserve(training.episodes.size());
    for (const KickTrainingEpisode& episode : training.episodes) {
      curve.push_back({episode.outcome == KickOutcome::kKicked, episode.seconds});
    }
    // where the hand-coded skill stands on held-out starts of the training's kind
    const KickSummary hand_coded = summarise(evaluate_hand_coded_kick(task, options.seed, kCurveReferenceEpisodes));
    plot_learning_curve(options.curve_path, curve, options.curve_window,
                        "ReinforceGng learning the kick, seed " + std::to_string(options.seed) + ", noise x" +
                            base::fixed_text(options.noise, 2),
                        CurveReference{"hand-coded kick_to, " + std::to_string(kCurveReferenceEpisodes) + " held-out starts",
                                       hand_coded.success_rate, hand_coded.mean_time_to_kick});
  }
  if (store) store->set_status(db::RunStatus::kFinished);

  KickTrainSummary summary;
  summary.wall_seconds = wall;
  const std::size_t tail = std::min(std::max<std::size_t>(1, training.episodes.size() / 10), training.episodes.size());
  std::vector<KickEpisode> last;
  for (std::size_t i = training.episodes.size() - tail; i < training.episodes.size(); ++i) {
    last.push_back({training.episodes[i].outcome, training.episodes[i].seconds});
  }
  summary.last_episodes = summarise(last);
  summary.nodes = training.policy.network.size();
  summary.max_nodes = training.policy.network.config().max_nodes;
  summary.database_run = store ? spec.name : "";
  return summary;
}

TrainSummary train_and_store(const TrainOptions& options, const std::optional<fs::path>& database,
                             const TrainingProgress& progress) {
  check_files({{options.output, "-o"}, {options.curve_path, "--curve"}}, {{options.config_path, "given as --config"}},
              database);
  const TrainingSetup setup = training_setup(options);
  // the database before training: a bad file or a name taken by another run fails now
  std::optional<TrainingStore> store;
  std::string run_name;
  if (database) {
    const db::LearningRunSpec spec = learning_run_spec(options, setup);
    run_name = spec.name;
    store.emplace(*database, spec);
  }

  const auto start = std::chrono::steady_clock::now();
  TrainingRun run = train_storing(options, setup, store, progress);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.policy.database_run = run_name;
  write_policy_file(options.output, run.policy);
  if (!options.curve_path.empty()) {
    plot_learning_curve(options.curve_path, run.episodes, options.curve_window,
                        "ReinforceGng learning the approach, seed " + std::to_string(options.seed) + ", noise " +
                            base::fixed_text(options.noise, 2));
  }
  if (store) store->set_status(db::RunStatus::kFinished);

  TrainSummary summary = training_summary(run);
  summary.wall_seconds = wall;
  summary.database_run = run.policy.database_run;
  return summary;
}

EvaluationResult evaluate_and_store(const EvaluateOptions& options, const std::optional<fs::path>& database) {
  check_files({{options.plot_path, "--plot"}}, {{options.policy_path, "given as --policy"}}, database);
  check_noise(options.noise);
  if (!options.plot_path.empty()) base::check_writable(options.plot_path, "trajectory plot");
  std::optional<ApproachPolicy> policy;
  if (!options.policy_path.empty()) policy.emplace(read_policy_file(options.policy_path));
  ApproachTaskConfig task = policy ? policy->task : ApproachTaskConfig{};
  task.noise.level = options.noise;
  task.check("--noise");
  if (database) check_storable(options, policy);

  const Controller hand_coded = [&task](const Observation& observation) {
    return hand_coded_action(observation, task);
  };
  std::vector<EpisodeRecord> learned_records;
  if (policy) learned_records = evaluate_controller(task, policy->greedy(), options.seed, options.episodes);
  EvaluationResult result;
  result.hand_coded = summarise(evaluate_controller(task, hand_coded, options.seed, options.episodes));
  if (database) store_evaluation(*database, *policy, learned_records, options.noise);
  if (!options.plot_path.empty()) plot_evaluation(options.plot_path, task, policy, hand_coded);

  if (policy) {
    const gng::GrowingNeuralGas& network = policy->network.network();
    result.learned = summarise(learned_records);
    result.policy =
        EvaluationResult::Policy{policy->episodes, policy->seed, network.size(), network.config().max_nodes};
  }
  return result;
}

}  // namespace teamtune::learning
