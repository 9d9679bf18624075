// The writer and reader processes of the concurrency and crash tests, and the maker of
// the fixture database the Python and command-line tests query.
//
//   db_test_helper write FILE RUN TRIALS MATCHES   continue run RUN up to TRIALS trials,
//                                                  printing "committed N" after each commit
//   db_test_helper read FILE STOP_FILE INTERVAL_MS query until STOP_FILE exists (then once
//                                                  more), verifying every trial it sees;
//                                                  prints a JSON summary, exit 1 on a problem
//   db_test_helper fixture FILE                    a small database with every kind of record
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <thread>

#include "db/reader.h"
#include "db/writer.h"
#include "tests/db/sample_records.h"

namespace {

using namespace teamtune::db;

int write(const std::string& file, const std::string& run_name, int trials, int matches) {
  Writer writer(file);
  const RunHandle run = writer.create_or_find_run(sample::run(run_name, matches));
  writer.record_event(run.id, run.created ? "started" : "resumed", "{}");
  for (int number = run.trial_count + 1; number <= trials; ++number) {
    writer.record_trial(run.id, sample::trial(number, matches));
    std::printf("committed %d\n", number);
    std::fflush(stdout);
  }
  writer.set_run_status(run.id, RunStatus::kFinished);
  return 0;
}

// What must hold for every trial a reader is shown.
std::string problem_with(const TrialDetail& trial) {
  const TrialRecord expected = sample::trial(trial.summary.number, trial.summary.match_count);
  if (trial.matches.size() != static_cast<std::size_t>(trial.summary.match_count)) {
    return "trial " + std::to_string(trial.summary.number) + " has " + std::to_string(trial.matches.size()) +
           " of its " + std::to_string(trial.summary.match_count) + " matches";
  }
  for (std::size_t i = 0; i < trial.matches.size(); ++i) {
    const MatchRow& seen = trial.matches[i];
    const MatchRow& want = expected.matches[i];
    if (seen.seed != want.seed || seen.goals_for != want.goals_for || seen.goals_against != want.goals_against ||
        seen.state_hash != want.state_hash || seen.stats_json != want.stats_json) {
      return "trial " + std::to_string(trial.summary.number) + " match " + std::to_string(i + 1) + " differs";
    }
  }
  if (trial.params.size() != expected.params.size()) return "trial " + std::to_string(trial.summary.number) + " params";
  if (trial.summary.objective != expected.objective) return "trial " + std::to_string(trial.summary.number) + " objective";
  return "";
}

int read(const std::string& file, const std::string& stop_file, int interval_ms) {
  int queries = 0;
  int errors = 0;
  int problems = 0;
  int trials_seen = 0;
  std::set<std::int64_t> verified;
  for (bool last = false; !last;) {
    last = std::filesystem::exists(stop_file);
    try {
      // a fresh connection each time, as each `teamtune trials` invocation opens one
      const Reader reader(file);
      for (const RunSummary& run : reader.runs()) {
        for (const TrialSummary& top : reader.trials(run.id, TrialOrder::kObjective, 10)) {
          if (top.match_count != static_cast<int>(top.wins + top.draws + top.losses)) {
            ++problems;
            std::cerr << "problem: trial " << top.number << " listed with " << top.wins + top.draws + top.losses
                      << " of its " << top.match_count << " matches\n";
          }
        }
        const auto all = reader.trials(run.id, TrialOrder::kNumber);
        trials_seen = std::max(trials_seen, static_cast<int>(all.size()));
        for (const TrialSummary& summary : all) {
          if (verified.count(summary.id) != 0 && summary.number != static_cast<int>(all.size())) continue;
          const auto trial = reader.trial(summary.id);
          const std::string problem = trial ? problem_with(*trial) : "listed trial vanished";
          if (!problem.empty()) {
            ++problems;
            std::cerr << "problem: " << problem << '\n';
          }
          verified.insert(summary.id);
        }
      }
      ++queries;
    } catch (const std::exception& error) {
      ++errors;
      std::cerr << "error: " << error.what() << '\n';
    }
    if (!last) std::this_thread::sleep_for(std::chrono::milliseconds(interval_ms));
  }
  std::cout << "{\"queries\": " << queries << ", \"errors\": " << errors << ", \"problems\": " << problems
            << ", \"trials_seen\": " << trials_seen << ", \"trials_verified\": " << verified.size() << "}\n";
  return errors == 0 && problems == 0 ? 0 : 1;
}

int fixture(const std::string& file) {
  // always the same content: start from nothing
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(file + suffix);
  Writer writer(file);
  // run 1: twelve trials of 8 matches, one failed, two validations
  const RunHandle overnight = writer.create_or_find_run(sample::run("overnight", 8));
  writer.record_event(overnight.id, "started", R"({"workers":2})");
  for (int number = 1; number <= 12; ++number) {
    TrialRecord trial = sample::trial(number, 8);
    if (number == 7) {
      trial.status = TrialStatus::kFailed;
      trial.objective.reset();
      trial.standard_error.reset();
      trial.failure_reason = "worker 2 exited with signal 11";
      trial.matches.resize(3);
    }
    writer.record_trial(overnight.id, trial);
  }
  const auto best = Reader(file).find_run("overnight")->best_trial_id;
  ValidationRecord validation;
  validation.label = "best";
  validation.trial_id = best;
  validation.objective = 0.75;
  validation.standard_error = 0.2;
  validation.wall_seconds = 12;
  for (int position = 1; position <= 6; ++position) validation.matches.push_back(sample::match(9000, position));
  writer.record_validation(overnight.id, validation);
  validation.label = "default";
  validation.trial_id.reset();
  validation.weights_json = R"({"attack_ours": {"ball_near_goal": 1.0}})";
  validation.objective = 0.25;
  writer.record_validation(overnight.id, validation);
  writer.record_event(overnight.id, "finished", R"({"reason":"maxeval"})");
  writer.set_run_status(overnight.id, RunStatus::kFinished);
  // run 2: interrupted after five trials of 4 matches
  const RunHandle quick = writer.create_or_find_run(sample::run("quick", 4));
  writer.record_event(quick.id, "started", "{}");
  for (int number = 1; number <= 5; ++number) writer.record_trial(quick.id, sample::trial(number, 4));
  writer.record_event(quick.id, "interrupted", R"({"signal":"SIGINT"})");
  writer.set_run_status(quick.id, RunStatus::kInterrupted);
  // a learning run with training and held-out episodes
  LearningRunSpec learning;
  learning.name = "approach";
  learning.algorithm = "reinforce-gng";
  learning.seed = 7;
  const LearningRunHandle approach = writer.create_or_find_learning_run(learning);
  std::vector<LearningEpisode> episodes;
  sample::SplitMix64 random(7);
  for (int number = 1; number <= 40; ++number) {
    LearningEpisode episode;
    episode.number = number;
    episode.trained_episodes = number - 1;
    episode.seed = static_cast<std::uint64_t>(number);
    episode.noise = 1;
    episode.success = random.uniform() < number / 50.0;
    episode.total_reward = episode.success ? 1 - random.uniform() * 0.5 : -random.uniform();
    episode.steps = 100 + random.below(400);
    if (episode.success) episode.time_to_kick = episode.steps * 0.01;
    episodes.push_back(episode);
  }
  for (int number = 1; number <= 10; ++number) {
    LearningEpisode episode;
    episode.phase = EpisodePhase::kEval;
    episode.number = number;
    episode.trained_episodes = 40;
    episode.seed = static_cast<std::uint64_t>(100000 + number);
    episode.noise = number <= 5 ? 0 : 1;
    episode.success = number % 3 != 0;
    episode.total_reward = episode.success ? 0.8 : -0.5;
    episode.steps = 200;
    if (episode.success) episode.time_to_kick = 2.0;
    episodes.push_back(episode);
  }
  writer.record_learning_episodes(approach.id, episodes);
  writer.set_learning_run_status(approach.id, RunStatus::kFinished);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "write" && argc == 6) return write(argv[2], argv[3], std::stoi(argv[4]), std::stoi(argv[5]));
    if (mode == "read" && argc == 5) return read(argv[2], argv[3], std::stoi(argv[4]));
    if (mode == "fixture" && argc == 3) return fixture(argv[2]);
    std::cerr << "usage: db_test_helper write FILE RUN TRIALS MATCHES | read FILE STOP_FILE INTERVAL_MS | fixture FILE\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "db_test_helper: " << error.what() << '\n';
    return 3;
  }
}
