// The determinism contract (docs/DETERMINISM.md).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include <nlohmann/json.hpp>

#include "base/text.h"
#include "agent/team.h"
#include "simcore/match.h"
#include "simcore/streams.h"

namespace teamtune::simcore {
namespace {

MatchResult play(std::uint64_t seed, double half_seconds, const std::string& left = "chaser",
                 const std::string& right = "chaser") {
  MatchConfig config;
  config.referee.half_seconds = half_seconds;
  Match match(config, seed, agent::parse_team_spec(left), agent::parse_team_spec(right));
  return match.run();
}

nlohmann::json without_wall_time(const MatchResult& result) {
  nlohmann::json j = result.to_json();
  j.erase("wall_seconds");
  return j;
}

TEST(DeterminismTest, SameSeedTwiceInOneProcessIsBitIdentical) {
  const MatchResult a = play(7, 30);
  const MatchResult b = play(7, 30);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.hash_checkpoints, b.hash_checkpoints);
  EXPECT_EQ(without_wall_time(a), without_wall_time(b));
}

TEST(DeterminismTest, DifferentSeedsDiffer) {
  const MatchResult a = play(7, 30);
  const MatchResult b = play(8, 30);
  EXPECT_NE(a.hash, b.hash);
  // already the first second differs (coin toss, noise, calibration)
  EXPECT_NE(a.hash_checkpoints.at(0), b.hash_checkpoints.at(0));
}

TEST(DeterminismTest, InterleavedMatchesInOneThreadDoNotDisturbEachOther) {
  const MatchResult alone = play(3, 10);
  MatchConfig config;
  config.referee.half_seconds = 10;
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  Match first(config, 3, chaser, chaser);
  Match second(config, 4, chaser, chaser);
  while (!first.finished()) {
    first.step();
    second.step();
  }
  EXPECT_EQ(first.result().hash, alone.hash);
}

// Reference scenarios whose hashes are constants: chaser vs chaser changes only with a
// deliberate change of physics, referee, perception or the chaser; mrb vs chaser also
// with one of the complete agent (world model, skills) or the decision layer (its
// situations, candidates, predictions, goal functions, default weights). The commit
// that changes one says why.
TEST(DeterminismTest, ReferenceScenarioHash) {
  const MatchResult result = play(42, 20);
  EXPECT_EQ(base::hash_hex(result.hash), "66677e8ea897a0d4") << "score " << result.score[0] << "-" << result.score[1];
}

TEST(DeterminismTest, DecisionLayerReferenceScenarioHash) {
  const MatchResult result = play(42, 20, "mrb", "chaser");
  EXPECT_EQ(base::hash_hex(result.hash), "3697aa7c6a21f3b4") << "score " << result.score[0] << "-" << result.score[1];
}

// A match saved mid-play and restored goes on bit for bit as it went on from there, as
// often as it is restored, and saving does not disturb it: the whole mutable state is
// in MatchState, the physics and the agents (docs/DETERMINISM.md, "Saving a match").
void expect_restores_bit_for_bit(const std::string& left, const std::string& right, std::uint64_t seed) {
  MatchConfig config;
  config.referee.half_seconds = 15;
  const MatchResult uninterrupted = play(seed, 15, left, right);
  // moments across the match: kick-off, play, restarts and the second half
  for (const double at : {0.0, 2.01, 3.37, 7.5, 14.99, 16.2, 23.13}) {
    Match match(config, seed, agent::parse_team_spec(left), agent::parse_team_spec(right), {true, 4});
    while (match.time() < at) match.step();
    const MatchSnapshot saved = match.snapshot();
    const MatchResult first = match.run();
    EXPECT_EQ(first.hash, uninterrupted.hash) << "saving at " << at << " s changed the match";
    const std::size_t frames = match.recorder()->frame_count();
    for (int again = 0; again < 2; ++again) {
      match.restore(saved);
      EXPECT_FALSE(match.finished());
      const MatchResult restored = match.run();
      EXPECT_EQ(restored.hash_checkpoints, first.hash_checkpoints) << "restored at " << at << " s";
      EXPECT_EQ(without_wall_time(restored), without_wall_time(first)) << "restored at " << at << " s";
      EXPECT_EQ(match.recorder()->frame_count(), frames);
    }
  }
}

TEST(DeterminismTest, SavedMatchRestoresBitForBit) {
  expect_restores_bit_for_bit("chaser", "chaser", 11);
  expect_restores_bit_for_bit("mrb", "chaser", 12);
  expect_restores_bit_for_bit("simple", "mrb", 13);
}

TEST(DeterminismTest, SnapshotOfAnotherMatchIsRefused) {
  MatchConfig config;
  config.referee.half_seconds = 2;
  const agent::TeamSpec chaser = agent::parse_team_spec("chaser");
  Match recorded(config, 1, chaser, chaser, {true, 4});
  Match plain(config, 1, chaser, chaser);
  EXPECT_THROW(plain.restore(recorded.snapshot()), std::invalid_argument);
}

}  // namespace
}  // namespace teamtune::simcore
