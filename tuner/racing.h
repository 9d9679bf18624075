// The race of a tuning run (docs/TUNING.md, "Racing"): who the incumbent is while the
// search goes on, and which candidate the final race chooses as the run's best. The
// rules are RaceRules (tuner/run_config.h); the blocks come from a BlockSource (a tuning
// run's is RunRace, tuner/run_race.h), which answers from the database what is stored and
// plays what is not, so that a resumed run takes every decision again exactly as before.
//
// While the search goes on, the trials of each batch (NLopt's one point, CMA-ES's
// generation) challenge the incumbent together, in rounds: each is compared with the
// incumbent on the blocks both have played and dropped as soon as the paired test says it
// is worse at the level; those still in play the incumbent's next block, all in one batch
// of matches; of those that have played all its blocks, the best by mean replaces the
// incumbent when its mean over them is higher. Either way the incumbent then plays one
// block more, up to max_blocks, so the candidate that stays incumbent has the most
// evidence. At the end the final race puts the incumbent and the
// best trials by their own objective on fresh blocks, round by round: after each round
// the leader is the highest mean over the fresh blocks, and whoever the paired test says
// is worse than the leader is out; the leader after the last round (or the last one in)
// is the run's best. The search itself is never told any of this: it sees each trial's
// own objective, as without racing.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <vector>

#include "db/records.h"
#include "tuner/paired_tests.h"
#include "tuner/run_config.h"

namespace teamtune::tuner {

struct Candidate {
  int number = 0;                // the trial's number
  std::int64_t trial_id = 0;
  double objective = 0;          // its own (training block 0) objective
  BlockValues training;          // per-match values by training block
  BlockValues final_blocks;      // ... by final block
};

class BlockSource {
 public:
  virtual ~BlockSource() = default;
  // The per-match values of each candidate on `block` of `kind`, in the candidates'
  // order: stored ones from the database, the others played now (all in one batch).
  // Nothing when the budget cannot pay for what would have to be played.
  virtual std::optional<std::vector<std::vector<double>>> blocks(const std::vector<const Candidate*>& candidates,
                                                                   db::BlockKind kind, int block) = 0;
  // A decision of the race, for the run's events (told once per decision, also on resume).
  virtual void decided(const std::string& kind, const nlohmann::json& detail) = 0;
};

class Racing {
 public:
  Racing(const RaceRules& rules, BlockSource& source) : rules_(rules), source_(source) {}

  // The trials of one batch (each with its training block 0, in trial order) meet the
  // incumbent together; the first ever becomes the incumbent.
  void challenge(std::vector<Candidate> challengers);
  // The final race among the incumbent and `top` (the trials with the highest objectives,
  // best first); returns the winner's trial number, or none without candidates.
  std::optional<int> final_race(std::vector<Candidate> top);

  const std::optional<Candidate>& incumbent() const { return incumbent_; }
  bool dropped(int number) const { return dropped_.count(number) != 0; }

 private:
  nlohmann::json comparison_json(const Comparison& comparison) const;

  RaceRules rules_;
  BlockSource& source_;
  std::optional<Candidate> incumbent_;
  std::set<int> dropped_;
};

}  // namespace teamtune::tuner
