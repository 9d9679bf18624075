#include "tuner/racing.h"

#include <algorithm>
#include <iterator>

namespace teamtune::tuner {

nlohmann::json Racing::comparison_json(const Comparison& comparison) const {
  return {{"blocks", comparison.blocks},
          {"matches", comparison.matches},
          {"mean_difference", comparison.mean_difference},
          {"standard_error", comparison.standard_error},
          {"upper_bound", comparison.upper_bound},
          {"level", rules_.level}};
}

void Racing::challenge(std::vector<Candidate> challengers) {
  if (challengers.empty()) return;
  std::size_t from = 0;
  if (!incumbent_) {
    source_.decided("race_incumbent", {{"trial", challengers.front().number}, {"replaces", nullptr}});
    incumbent_ = std::move(challengers.front());
    if (challengers.size() == 1) return;  // nothing to compare it with yet
    from = 1;
  }
  Candidate& incumbent = *incumbent_;
  std::vector<Candidate> alive(std::make_move_iterator(challengers.begin() + static_cast<std::ptrdiff_t>(from)),
                               std::make_move_iterator(challengers.end()));
  // rounds: every challenger still in plays the incumbent's next block, all in one batch
  for (;;) {
    std::vector<Candidate> in;
    for (Candidate& candidate : alive) {
      const Comparison comparison = compare(candidate.training, incumbent.training, rules_.level);
      if (!comparison.worse) {
        in.push_back(std::move(candidate));
        continue;
      }
      nlohmann::json detail = comparison_json(comparison);
      detail["trial"] = candidate.number;
      detail["incumbent"] = incumbent.number;
      source_.decided("race_dropped", detail);
      dropped_.insert(candidate.number);
    }
    alive = std::move(in);
    // they advance in step: all have played the same blocks
    const int next = alive.empty() ? 0 : static_cast<int>(alive.front().training.size());
    if (alive.empty() || next >= static_cast<int>(incumbent.training.size())) break;
    std::vector<const Candidate*> round;
    for (const Candidate& candidate : alive) round.push_back(&candidate);
    const auto values = source_.blocks(round, db::BlockKind::kTraining, next);
    // undecided while the budget cannot pay for the next block: none replaces the
    // incumbent nor is dropped, and the incumbent plays no more
    if (!values) return;
    for (std::size_t i = 0; i < alive.size(); ++i) alive[i].training[next] = (*values)[i];
  }
  // of those that matched the incumbent on all its blocks, the best mean (ties to the
  // earlier trial) replaces it when better
  Candidate* best = nullptr;
  for (Candidate& candidate : alive) {
    if (best == nullptr || mean_of(candidate.training) > mean_of(best->training)) best = &candidate;
  }
  if (best != nullptr) {
    const Comparison comparison = compare(best->training, incumbent.training, rules_.level);
    if (comparison.mean_difference > 0) {
      nlohmann::json detail = comparison_json(comparison);
      detail["trial"] = best->number;
      detail["replaces"] = incumbent.number;
      source_.decided("race_incumbent", detail);
      incumbent_ = std::move(*best);
    }
  }
  if (static_cast<int>(incumbent_->training.size()) < rules_.max_blocks) {
    const int block = static_cast<int>(incumbent_->training.size());
    if (const auto values = source_.blocks({&*incumbent_}, db::BlockKind::kTraining, block)) {
      incumbent_->training[block] = values->front();
    }
  }
}

std::optional<int> Racing::final_race(std::vector<Candidate> top) {
  std::vector<Candidate> field;
  if (incumbent_) field.push_back(*incumbent_);
  for (Candidate& candidate : top) {
    if (static_cast<int>(field.size()) >= rules_.final_candidates) break;
    const bool in = std::any_of(field.begin(), field.end(), [&](const Candidate& c) { return c.number == candidate.number; });
    if (!in && !dropped(candidate.number)) field.push_back(std::move(candidate));
  }
  if (field.empty()) return std::nullopt;
  // the field in trial order: the batch and every tie then follow the trial numbers
  std::sort(field.begin(), field.end(), [](const Candidate& a, const Candidate& b) { return a.number < b.number; });
  nlohmann::json entrants = nlohmann::json::array();
  for (const Candidate& c : field) entrants.push_back(c.number);
  source_.decided("race_final_started", {{"candidates", entrants}});

  std::size_t leader = 0;
  for (int block = 0; block < rules_.final_blocks && field.size() > 1; ++block) {
    std::vector<const Candidate*> round;
    for (const Candidate& c : field) round.push_back(&c);
    const auto values = source_.blocks(round, db::BlockKind::kFinal, block);
    if (!values) break;
    for (std::size_t i = 0; i < field.size(); ++i) field[i].final_blocks[block] = (*values)[i];
    leader = 0;
    for (std::size_t i = 1; i < field.size(); ++i) {
      if (mean_of(field[i].final_blocks) > mean_of(field[leader].final_blocks)) leader = i;
    }
    std::vector<Candidate> survivors;
    std::size_t new_leader = 0;
    for (std::size_t i = 0; i < field.size(); ++i) {
      const Comparison comparison = compare(field[i].final_blocks, field[leader].final_blocks, rules_.level);
      if (i != leader && comparison.worse) {
        nlohmann::json detail = comparison_json(comparison);
        detail["trial"] = field[i].number;
        detail["leader"] = field[leader].number;
        source_.decided("race_final_dropped", detail);
        continue;
      }
      if (i == leader) new_leader = survivors.size();
      survivors.push_back(std::move(field[i]));
    }
    field = std::move(survivors);
    leader = new_leader;
  }
  const Candidate& winner = field[leader];
  source_.decided("race_final_winner", {{"trial", winner.number},
                                        {"final_blocks", winner.final_blocks.size()},
                                        {"final_mean", mean_of(winner.final_blocks)},
                                        {"final_matches", match_count(winner.final_blocks)},
                                        {"objective", winner.objective}});
  return winner.number;
}

}  // namespace teamtune::tuner
