#include "tuner/run_race.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "tuner/match_plan.h"
#include "tuner/objective.h"
#include "tuner/stored_run.h"

namespace teamtune::tuner {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

std::int64_t final_race_reserve(const RunConfig& config) {
  if (!config.race) return 0;
  return static_cast<std::int64_t>(config.race->final_candidates) * config.race->final_blocks * config.matches;
}

RunRace::RunRace(const RunConfig& config, const RaceDatabase& database, execution::MatchExecutor& executor,
                 process::Progress& progress, const process::StopRequests* stops, MatchBudget& budget)
    : config_(config),
      database_(database),
      executor_(executor),
      progress_(progress),
      stops_(stops),
      budget_(budget),
      racing_(*config.race, *this) {
  for (const db::StoredEvent& event : database_.reader.events(database_.run_id)) {
    if (event.kind.rfind("race_", 0) == 0) recorded_decisions_.insert(event.kind + event.detail_json);
  }
}

// a failed trial does not race
void RunRace::challenge(int first, int count) {
  std::vector<Candidate> challengers;
  for (int number = first; number < first + count; ++number) {
    const auto trial = database_.reader.trial_by_number(database_.run_id, number);
    if (trial && trial->summary.objective) challengers.push_back(candidate(*trial));
  }
  racing_.challenge(std::move(challengers));
}

std::optional<db::TrialDetail> RunRace::final_race() {
  std::vector<Candidate> top;
  for (const db::TrialSummary& trial : database_.reader.trials(database_.run_id, db::TrialOrder::kObjective)) {
    if (!trial.objective) continue;
    if (static_cast<int>(top.size()) >= config_.race->final_candidates + static_cast<int>(racing_.incumbent().has_value())) break;
    if (racing_.dropped(trial.number)) continue;
    top.push_back(candidate(*database_.reader.trial(trial.id)));
  }
  progress_.message("final race among " + std::to_string(std::min<std::size_t>(top.size(), static_cast<std::size_t>(config_.race->final_candidates))) +
                    " candidates on up to " + std::to_string(config_.race->final_blocks) + " fresh blocks");
  const std::optional<int> winner = racing_.final_race(std::move(top));
  if (!winner) return std::nullopt;
  std::optional<db::TrialDetail> trial = database_.reader.trial_by_number(database_.run_id, *winner);
  database_.writer.set_chosen_trial(database_.run_id, trial->summary.id);
  return trial;
}

Candidate RunRace::candidate(const db::TrialDetail& trial) const {
  Candidate c;
  c.number = trial.summary.number;
  c.trial_id = trial.summary.id;
  c.objective = *trial.summary.objective;
  c.training[0] = values_of(trial.matches);
  return c;
}

// The objective's value of each stored match: what the race compares, the same for a
// match played now and one read back
std::vector<double> RunRace::values_of(const std::vector<db::MatchRow>& matches) const {
  std::vector<double> values;
  values.reserve(matches.size());
  for (const db::MatchRow& match : matches) {
    values.push_back(config_.objective.value(stored_match_terms(match, config_.matches, database_.file)));
  }
  return values;
}

std::optional<std::vector<std::vector<double>>> RunRace::blocks(const std::vector<const Candidate*>& candidates,
                                                                 db::BlockKind kind, int block) {
  std::vector<std::vector<double>> values(candidates.size());
  std::vector<const Candidate*> missing;
  std::vector<std::size_t> missing_at;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    bool stored = false;
    for (const db::StoredBlock& b : database_.reader.blocks(candidates[i]->trial_id, true)) {
      if (b.kind != kind || b.block != block) continue;
      values[i] = values_of(b.matches);
      stored = true;
    }
    if (!stored) {
      missing.push_back(candidates[i]);
      missing_at.push_back(i);
    }
  }
  if (!missing.empty()) {
    const std::int64_t cost = static_cast<std::int64_t>(missing.size()) * config_.matches;
    if (stops_ != nullptr && stops_->count() > 0) throw RaceStopped{};
    // the budget, unlike a signal, ends a race alike in every session
    if (!budget_.fits(cost, kind == db::BlockKind::kFinal)) return std::nullopt;
    std::vector<std::vector<double>> played = play_blocks(missing, kind, block);
    if (played.size() != missing.size()) return std::nullopt;
    for (std::size_t j = 0; j < missing.size(); ++j) values[missing_at[j]] = std::move(played[j]);
  }
  budget_.used += static_cast<std::int64_t>(candidates.size()) * config_.matches;
  return values;
}

// The candidates' matches on the block, as one batch, each stored as a block of its trial;
// fewer values than candidates when a match failed twice (the race then waits)
std::vector<std::vector<double>> RunRace::play_blocks(const std::vector<const Candidate*>& candidates,
                                                      db::BlockKind kind, int block) {
  const std::vector<MatchSlot> plan = match_plan(
      kind == db::BlockKind::kFinal ? config_.final_block_seeds(block) : config_.block_seeds(block),
      static_cast<int>(config_.opponents.size()), config_.matches);
  const std::string what = std::string(kind == db::BlockKind::kFinal ? "final" : "training") + " block " +
                           std::to_string(block) + " of trial ";
  std::vector<execution::MatchTask> tasks;
  std::vector<evaluator::Weights> weights;
  for (std::size_t j = 0; j < candidates.size(); ++j) {
    const auto trial = database_.reader.trial(candidates[j]->trial_id);
    weights.push_back(weights_of(trial->params, config_, "trial " + std::to_string(trial->summary.id)));
    for (execution::MatchTask& task : plan_tasks(plan, config_.opponents, weights.back(), what + std::to_string(candidates[j]->number))) {
      task.group = static_cast<int>(j);
      tasks.push_back(std::move(task));
    }
  }
  const auto start = Clock::now();
  const std::vector<execution::MatchOutcome> outcomes = executor_.play(config_.match_config, tasks);
  const double wall = seconds_since(start) / static_cast<double>(candidates.size());
  std::vector<std::vector<double>> values;
  for (std::size_t j = 0; j < candidates.size(); ++j) {
    db::BlockRecord record;
    record.kind = kind;
    record.block = block;
    record.wall_seconds = wall;
    std::vector<MatchTerms> terms;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      const execution::MatchOutcome& outcome = outcomes[j * plan.size() + i];
      if (!outcome.played) {
        const std::string reason = outcome.failures.empty() ? "not played" : outcome.failures.back();
        database_.writer.record_event(database_.run_id, "race_block_failed",
                                      nlohmann::json{{"trial", candidates[j]->number}, {"kind", db::to_string(kind)},
                                                     {"block", block}, {"reason", reason}}
                                          .dump());
        return {};
      }
      const std::string& opponent = config_.opponents[static_cast<std::size_t>(plan[i].opponent)].name;
      record.matches.push_back(match_row(plan[i], opponent, *outcome.played));
      terms.push_back(match_terms(plan[i], *outcome.played, config_.matches));
    }
    const Score score = trial_score(config_.objective, terms);
    record.objective = score.objective;
    record.standard_error = score.standard_error;
    record.terms_json = terms_json(score.term_means).dump();
    database_.writer.record_block(candidates[j]->trial_id, record);
    values.push_back(values_of(record.matches));
  }
  return values;
}

void RunRace::decided(const std::string& kind, const nlohmann::json& detail) {
  const std::string text = detail.dump();
  if (!recorded_decisions_.insert(kind + text).second) return;
  database_.writer.record_event(database_.run_id, kind, text);
}

}  // namespace teamtune::tuner
