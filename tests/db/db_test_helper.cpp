// The writer and reader processes of the concurrency and crash tests, and the maker of
// the fixture database the Python and command-line tests query.
//
//   db_test_helper write FILE RUN TRIALS MATCHES   continue run RUN up to TRIALS trials,
//                                                  each followed by its sample::extra_blocks
//                                                  (one commit each), printing "committed N"
//                                                  after each trial's last commit
//   db_test_helper read FILE STOP_FILE INTERVAL_MS query until STOP_FILE exists (then once
//                                                  more), verifying every trial it sees;
//                                                  prints a JSON summary, exit 1 on a problem
//   db_test_helper fixture FILE                    a small database with every kind of record
#include <algorithm>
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
    const std::int64_t trial_id = writer.record_trial(run.id, sample::trial(number, matches));
    for (const auto& [kind, block] : sample::extra_blocks(number)) {
      writer.record_block(trial_id, sample::block(number, kind, block, matches));
    }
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

// What must hold for the blocks of a trial a reader is shown: training block 0 is the
// trial's own evaluation, then a prefix of its extra blocks (the writer may not have
// committed the rest yet, or have been killed before), each with all its matches.
std::string problem_with_blocks(const TrialDetail& trial, const std::vector<StoredBlock>& blocks) {
  const int number = trial.summary.number;
  const std::string name = "trial " + std::to_string(number);
  if (blocks.empty() || blocks[0].kind != BlockKind::kTraining || blocks[0].block != 0) {
    return name + " has no training block 0";
  }
  if (blocks[0].objective != trial.summary.objective || blocks[0].match_count != trial.summary.match_count) {
    return name + ": training block 0 differs from the trial";
  }
  const auto extra = sample::extra_blocks(number);
  if (blocks.size() - 1 > extra.size()) return name + " has " + std::to_string(blocks.size()) + " blocks";
  const std::size_t training = static_cast<std::size_t>(
      std::count_if(blocks.begin(), blocks.end(), [](const StoredBlock& b) { return b.kind == BlockKind::kTraining; }));
  for (std::size_t i = 1; i < blocks.size(); ++i) {
    // extra blocks are written training first, as blocks() orders them, so the stored ones are a prefix
    if (blocks[i].kind != extra[i - 1].first || blocks[i].block != extra[i - 1].second) {
      return name + ": block " + std::to_string(i) + " is not the expected one (" + std::to_string(training) +
             " training)";
    }
    const BlockRecord expected = sample::block(number, blocks[i].kind, blocks[i].block, trial.summary.match_count);
    if (blocks[i].objective != expected.objective || blocks[i].terms_json != expected.terms_json) {
      return name + ": block " + std::to_string(i) + " objective or terms";
    }
    if (blocks[i].matches.size() != expected.matches.size() ||
        static_cast<int>(blocks[i].matches.size()) != blocks[i].match_count) {
      return name + ": block " + std::to_string(i) + " has " + std::to_string(blocks[i].matches.size()) +
             " of its " + std::to_string(blocks[i].match_count) + " matches";
    }
    for (std::size_t m = 0; m < expected.matches.size(); ++m) {
      if (blocks[i].matches[m].state_hash != expected.matches[m].state_hash ||
          blocks[i].matches[m].seed != expected.matches[m].seed) {
        return name + ": block " + std::to_string(i) + " match " + std::to_string(m + 1) + " differs";
      }
    }
  }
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
          // the last pass verifies everything again: blocks committed after a trial's first check
          if (!last && verified.count(summary.id) != 0 && summary.number != static_cast<int>(all.size())) continue;
          const auto trial = reader.trial(summary.id);
          std::string problem = trial ? problem_with(*trial) : "listed trial vanished";
          if (problem.empty()) problem = problem_with_blocks(*trial, reader.blocks(summary.id, true));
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
  // racing: the three best trials play training blocks 1 and 2, then a final race of two
  // blocks; its winner (the best mean over the final blocks) becomes the run's best
  std::int64_t winner = 0;
  double winner_objective = 0;
  for (const TrialSummary& candidate : Reader(file).trials(overnight.id, TrialOrder::kObjective, 3)) {
    for (int block = 1; block <= 2; ++block) {
      writer.record_block(candidate.id, sample::block(candidate.number, BlockKind::kTraining, block, 8));
    }
    double final_objective = 0;
    for (int block = 0; block <= 1; ++block) {
      const BlockRecord race = sample::block(candidate.number, BlockKind::kFinal, block, 8);
      writer.record_block(candidate.id, race);
      final_objective += race.objective / 2;
    }
    if (winner == 0 || final_objective > winner_objective) {
      winner = candidate.id;
      winner_objective = final_objective;
    }
  }
  writer.set_chosen_trial(overnight.id, winner);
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
