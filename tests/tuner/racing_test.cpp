// The race's rules (tuner/racing.h) on synthetic blocks with a known answer; the race
// inside a tuning run, stored and resumed, is in tests/tuner/tune_race_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "base/random.h"
#include "tuner/racing.h"

namespace teamtune::tuner {
namespace {

// Blocks of a candidate whose true value is `truth[number]`: per-match values truth +
// seed part + own part, as FunctionExecutor draws them.
class SyntheticBlocks final : public BlockSource {
 public:
  explicit SyntheticBlocks(std::map<int, double> truth, int matches = 16) : truth_(std::move(truth)), matches_(matches) {}

  std::optional<std::vector<std::vector<double>>> blocks(const std::vector<const Candidate*>& candidates,
                                                           db::BlockKind kind, int block) override {
    if (budget_ >= 0 && played_ + static_cast<int>(candidates.size()) * matches_ > budget_) return std::nullopt;
    std::vector<std::vector<double>> values;
    for (const Candidate* c : candidates) {
      values.push_back(draw(c->number, kind == db::BlockKind::kFinal ? 1000 + block : block));
      played_ += matches_;
      asked.push_back({c->number, std::string(db::to_string(kind)) + " " + std::to_string(block)});
    }
    ++calls;
    return values;
  }
  void decided(const std::string& kind, const nlohmann::json& detail) override { decisions.push_back({kind, detail}); }

  std::vector<double> draw(int number, int block) const {
    std::vector<double> values;
    for (int i = 0; i < matches_; ++i) {
      base::Random seed_part(base::derive_seed(static_cast<std::uint64_t>(block), static_cast<std::uint64_t>(i)));
      base::Random own(base::derive_seed(static_cast<std::uint64_t>(number * 7919 + block), static_cast<std::uint64_t>(i)));
      values.push_back(truth_.at(number) + 0.5 * seed_part.normal() + 0.5 * own.normal());
    }
    return values;
  }
  Candidate candidate(int number) const {
    Candidate c;
    c.number = number;
    c.trial_id = number;
    c.training[0] = draw(number, 0);
    c.objective = mean_of(c.training);
    return c;
  }
  int count(const std::string& kind) const {
    int n = 0;
    for (const auto& d : decisions) n += d.first == kind ? 1 : 0;
    return n;
  }

  std::vector<std::pair<std::string, nlohmann::json>> decisions;
  std::vector<std::pair<int, std::string>> asked;
  int budget_ = -1;
  int calls = 0;  // batches asked for
  int played_ = 0;

 private:
  std::map<int, double> truth_;
  int matches_;
};

TEST(Racing, AClearlyWorseChallengerIsDroppedAfterItsFirstBlock) {
  SyntheticBlocks source({{1, 0.0}, {2, -2.0}});
  Racing racing(RaceRules{}, source);
  racing.challenge({source.candidate(1)});
  ASSERT_TRUE(racing.incumbent());
  EXPECT_EQ(racing.incumbent()->number, 1);
  source.asked.clear();
  racing.challenge({source.candidate(2)});
  EXPECT_TRUE(racing.dropped(2));
  EXPECT_EQ(racing.incumbent()->number, 1);
  EXPECT_EQ(source.count("race_dropped"), 1);
  // the dropped one played nothing more; the incumbent one block more
  ASSERT_EQ(source.asked.size(), 1u);
  EXPECT_EQ(source.asked[0], (std::pair<int, std::string>{1, "training 1"}));
}

TEST(Racing, ABetterChallengerPlaysTheIncumbentsBlocksAndReplacesIt) {
  SyntheticBlocks source({{1, 0.0}, {2, 0.0}, {3, 0.4}});
  Racing racing(RaceRules{}, source);
  racing.challenge({source.candidate(1)});
  racing.challenge({source.candidate(2)});  // equal: not dropped (most likely), not better on all
  const int incumbent_blocks = static_cast<int>(racing.incumbent()->training.size());
  racing.challenge({source.candidate(3)});
  EXPECT_EQ(racing.incumbent()->number, 3);
  EXPECT_FALSE(racing.dropped(3));
  // it had to play as many blocks as the incumbent it met, then one more as incumbent
  EXPECT_EQ(static_cast<int>(racing.incumbent()->training.size()), incumbent_blocks + 1);
}

TEST(Racing, TheChallengersOfABatchPlayEachRoundTogetherAndTheBestReplacesTheIncumbent) {
  SyntheticBlocks source({{1, 0.0}, {2, -3.0}, {3, 0.1}, {4, 1.0}, {5, 0.4}, {6, -3.0}});
  Racing racing(RaceRules{}, source);
  racing.challenge({source.candidate(1)});  // the incumbent
  racing.challenge({source.candidate(2)});  // dropped; the incumbent plays training 1
  ASSERT_EQ(racing.incumbent()->training.size(), 2u);
  source.asked.clear();
  source.calls = 0;
  racing.challenge({source.candidate(3), source.candidate(4), source.candidate(5), source.candidate(6)});
  // 6 is far worse: out after its own block; the others play block 1 in one batch, then
  // the new incumbent one block more
  EXPECT_TRUE(racing.dropped(6));
  EXPECT_EQ(source.calls, 2);
  EXPECT_EQ(racing.incumbent()->number, 4);
  int round_one = 0;
  for (const auto& [number, block] : source.asked) round_one += block == "training 1" ? 1 : 0;
  EXPECT_GE(round_one, 2);
  EXPECT_EQ(source.asked.back(), (std::pair<int, std::string>{4, "training 2"}));
}

TEST(Racing, TheFinalRaceFindsTheTrulyBestNotTheLuckiest) {
  // candidate 5 had the luckiest training block (its objective is set high by hand);
  // candidate 3 is truly best
  std::map<int, double> truth{{1, 0.0}, {2, 0.1}, {3, 0.5}, {4, 0.2}, {5, 0.0}};
  SyntheticBlocks source(truth);
  Racing racing(RaceRules{.level = 0.05, .max_blocks = 1, .final_candidates = 5, .final_blocks = 6}, source);
  std::vector<Candidate> top;
  for (int n : {5, 3, 4, 2, 1}) {
    Candidate c = source.candidate(n);
    if (n == 5) c.objective = 9;
    top.push_back(c);
  }
  const std::optional<int> winner = racing.final_race(top);
  ASSERT_TRUE(winner);
  EXPECT_EQ(*winner, 3);
  EXPECT_EQ(source.count("race_final_winner"), 1);
  EXPECT_GE(source.count("race_final_dropped"), 1);
}

TEST(Racing, AChallengerTheBudgetCannotPayForStaysUndecided) {
  SyntheticBlocks source({{1, 0.0}, {2, 0.0}});
  Racing racing(RaceRules{}, source);
  racing.challenge({source.candidate(1)});  // the incumbent
  source.budget_ = source.played_;        // nothing more
  racing.challenge({source.candidate(2)});
  EXPECT_EQ(racing.incumbent()->number, 1);
  EXPECT_FALSE(racing.dropped(2));
}

}  // namespace
}  // namespace teamtune::tuner
