// A learning run of the approach skill as `teamtune learn` runs it: training (or a
// held-out evaluation) from the options of one command to the summary it prints, with
// the learning run and its episodes stored in a trial database when one is given
// (docs/LEARNING.md, "Database").
//
// The options mirror the command's flags, and bad input throws std::invalid_argument
// naming the file, or the flag (--noise, --db, ...), and the value at fault.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "learning/approach_learning.h"
#include "learning/kick_learning.h"

namespace teamtune::learning {

// `learn approach`
struct TrainOptions {
  int episodes = 10000;
  std::uint64_t seed = 1;
  double noise = 0;          // the task's noise level, over the config file's
  std::string config_path;   // {"task": {...}, "learner": {...}} over the defaults; "" for none
  std::string output;        // the policy file
  std::string curve_path;    // the learning curve (PNG); "" for none
  int curve_window = 200;    // training episodes per point of the curve
  std::string run_name;      // the learning run in the database; "" for approach-seed<S>-episodes<N>-noise<X>
};

struct TrainSummary {
  double wall_seconds = 0;           // of the training, database writes included
  EvaluationSummary last_episodes;   // the last tenth of training: where it ended
  int nodes = 0;                     // of the trained network
  int max_nodes = 0;
  std::size_t edges = 0;
  std::string database_run;          // the learning run's name; "" without a database
};

// Called after every training episode, once the episode is queued for the database.
using TrainingProgress = std::function<void(const EpisodeRecord&)>;

// Trains ReinforceGng, writes the policy file (and the curve) and returns the summary.
// Everything that can be checked is checked before training: the options, the config
// file, that the output files can be written and, with `database`, the file and the
// run's name (a name already stored is refused). There the run is created with the whole
// config, every training episode is stored (phase train, 1 000 per transaction), and
// the run ends 'finished', or 'failed' when training throws.
TrainSummary train_and_store(const TrainOptions& options, const std::optional<std::filesystem::path>& database,
                             const TrainingProgress& progress = {});

// `learn evaluate`
struct EvaluateOptions {
  std::string policy_path;  // "" evaluates the hand-coded controller alone
  int episodes = 1000;
  std::uint64_t seed = 1;   // of the held-out episodes
  double noise = 0;
  std::string plot_path;    // four sample trajectories of each controller (PNG); "" for none
};

struct EvaluationResult {
  EvaluationSummary hand_coded;
  std::optional<EvaluationSummary> learned;  // with a policy
  // how the policy was trained, with a policy
  struct Policy {
    int training_episodes = 0;
    std::uint64_t training_seed = 0;
    int nodes = 0;
    int max_nodes = 0;
  };
  std::optional<Policy> policy;
};

// Runs the held-out episodes with the policy (if any) and the hand-coded controller and
// draws the trajectories. With `database`, the policy's episodes are stored under the
// learning run it was trained as (phase eval, numbered after the run's earlier
// evaluations); that needs a policy trained with a database.
EvaluationResult evaluate_and_store(const EvaluateOptions& options,
                                    const std::optional<std::filesystem::path>& database);

// `learn kick`
struct KickTrainOptions {
  int episodes = 20000;
  std::uint64_t seed = 1;
  double noise = 1;          // the kick task's vision noise multiplier
  double still_share = 0.5;  // the share of training starts with the ball at rest
  std::string output;        // the kick policy file
  std::string curve_path;    // the learning curve (PNG); "" for none
  int curve_window = 1000;   // training episodes per point of the curve
  std::string run_name;      // the learning run in the database; "" for kick-seed<S>-episodes<N>-noise<X>
};

struct KickTrainSummary {
  double wall_seconds = 0;        // of the training, database writes included
  KickSummary last_episodes;      // the last tenth of training (exploring): where it ended
  int nodes = 0;
  int max_nodes = 0;
  std::string database_run;       // the learning run's name; "" without a database
};

// train_kick with the defaults of learning/kick_learning.h, the kick policy written (with
// training.database_run) and the curve drawn; with `database`, as train_and_store: checked
// before training, every training episode stored (phase train), the run 'finished' or
// 'failed'.
KickTrainSummary train_kick_and_store(const KickTrainOptions& options, const std::optional<std::filesystem::path>& database,
                                      const KickTrainingProgress& progress = {});

}  // namespace teamtune::learning
