// Deterministic sample records for the database tests and benchmarks: the content of
// trial n is a pure function of (n, match count), so a reader can verify every value it
// sees without talking to the writer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "db/records.h"

namespace teamtune::db::sample {

// SplitMix64: one small, fully specified generator (no std distributions,
// docs/DETERMINISM.md).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  // uniform in [0, 1)
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  // uniform integer in [0, n)
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }

 private:
  std::uint64_t state_;
};

inline const std::vector<std::string>& situations() {
  static const std::vector<std::string> kNames{"attack_ours", "midfield_loose", "defence_theirs"};
  return kNames;
}

inline const std::vector<std::string>& goals() {
  static const std::vector<std::string> kNames{"ball_near_goal", "possession", "free_partners", "maintain"};
  return kNames;
}

// A stats object shaped like MatchResult::to_json()["stats"] (docs/FILE-FORMATS.md).
inline std::string stats_json(SplitMix64& random) {
  const double possession = 0.3 + 0.4 * random.uniform();
  auto team = [&random](double share) {
    return std::string("{\"kicks\":") + std::to_string(20 + random.below(40)) +
           ",\"outs\":" + std::to_string(random.below(8)) +
           ",\"passes_attempted\":" + std::to_string(5 + random.below(20)) +
           ",\"passes_completed\":" + std::to_string(random.below(5)) +
           ",\"possession\":" + std::to_string(share) + ",\"shots\":" + std::to_string(random.below(10)) + "}";
  };
  return "{\"corner_kicks\":" + std::to_string(random.below(6)) + ",\"drop_balls\":" + std::to_string(random.below(3)) +
         ",\"goal_kicks\":" + std::to_string(random.below(6)) + ",\"kick_ins\":" + std::to_string(random.below(10)) +
         ",\"left\":" + team(possession) + ",\"right\":" + team(1 - possession) + "}";
}

inline MatchRow match(int trial_number, int position) {
  SplitMix64 random(static_cast<std::uint64_t>(trial_number) * 1000003ULL + static_cast<std::uint64_t>(position));
  MatchRow row;
  row.seed = static_cast<std::uint64_t>(1000 + (position - 1) / 2);  // both sides of each seed
  row.opponent = position % 4 < 2 ? "chaser" : "idle";
  row.side = position % 2 == 1 ? Side::kLeft : Side::kRight;
  row.goals_for = random.below(5);
  row.goals_against = random.below(4);
  row.state_hash = random.next();
  row.stats_json = stats_json(random);
  row.wall_seconds = 0.5 + random.uniform();
  return row;
}

inline std::vector<TrialParam> params(int trial_number) {
  SplitMix64 random(static_cast<std::uint64_t>(trial_number) * 7919ULL);
  std::vector<TrialParam> rows;
  for (const std::string& situation : situations()) {
    for (const std::string& goal : goals()) rows.push_back({situation, goal, random.uniform()});
  }
  return rows;
}

// The objective terms of some matches as the tuner stores them: a JSON object of means.
inline std::string terms_json(const std::vector<MatchRow>& matches) {
  double goals_for = 0;
  double goals_against = 0;
  for (const MatchRow& row : matches) {
    goals_for += row.goals_for;
    goals_against += row.goals_against;
  }
  const auto n = static_cast<double>(matches.size());
  return "{\"goals_against\":" + std::to_string(goals_against / n) + ",\"goals_for\":" + std::to_string(goals_for / n) +
         "}";
}

// Trial `number` of a run whose trials play `match_count` matches; objective = mean goal
// difference with its standard error, terms the mean goals.
inline TrialRecord trial(int number, int match_count) {
  TrialRecord record;
  record.number = number;
  record.params = params(number);
  double sum = 0;
  double sum_squares = 0;
  for (int position = 1; position <= match_count; ++position) {
    record.matches.push_back(match(number, position));
    const double difference = record.matches.back().goals_for - record.matches.back().goals_against;
    sum += difference;
    sum_squares += difference * difference;
  }
  const double n = match_count;
  record.objective = sum / n;
  if (match_count >= 2) {
    const double variance = (sum_squares - sum * sum / n) / (n - 1);
    record.standard_error = std::sqrt(std::max(0.0, variance) / n);
  }
  record.wall_seconds = 0.8 * n;
  record.terms_json = terms_json(record.matches);
  return record;
}

// Block `block` of kind `kind` of trial `number`: `match_count` matches on seeds of its
// own (2000 + 100 * the block's index + ...), objective = mean goal difference, terms the
// mean goals for and against. Different for every (number, kind, block).
inline BlockRecord block(int number, BlockKind kind, int block, int match_count) {
  const int index = 1 + 2 * block + (kind == BlockKind::kFinal ? 1 : 0);
  BlockRecord record;
  record.kind = kind;
  record.block = block;
  double sum = 0;
  double sum_squares = 0;
  for (int position = 1; position <= match_count; ++position) {
    MatchRow row = match(number + 10000000 * index, position);
    row.seed = static_cast<std::uint64_t>(2000 + 100 * index + (position - 1) / 2);
    const double difference = row.goals_for - row.goals_against;
    sum += difference;
    sum_squares += difference * difference;
    record.matches.push_back(std::move(row));
  }
  const double n = match_count;
  record.objective = sum / n;
  if (match_count >= 2) {
    record.standard_error = std::sqrt(std::max(0.0, (sum_squares - sum * sum / n) / (n - 1)) / n);
  }
  record.terms_json = terms_json(record.matches);
  record.wall_seconds = 0.8 * n;
  return record;
}

// The blocks the writer of the concurrency and crash tests adds after trial `number`, in
// the order it records them: every 10th trial plays training block 1, every 25th also
// final blocks 0 and 1.
inline std::vector<std::pair<BlockKind, int>> extra_blocks(int number) {
  std::vector<std::pair<BlockKind, int>> blocks;
  if (number % 10 == 0) blocks.emplace_back(BlockKind::kTraining, 1);
  if (number % 25 == 0) {
    blocks.emplace_back(BlockKind::kFinal, 0);
    blocks.emplace_back(BlockKind::kFinal, 1);
  }
  return blocks;
}

inline RunSpec run(const std::string& name, int match_count) {
  RunSpec spec;
  spec.name = name;
  spec.algorithm = "LN_SBPLX";
  spec.seed = 42;
  for (int i = 0; i < (match_count + 1) / 2; ++i) spec.seeds.push_back(static_cast<std::uint64_t>(1000 + i));
  spec.config_json = R"({"algorithm":"LN_SBPLX","seed":42,"matches":)" + std::to_string(match_count) +
                     R"(,"opponents":["chaser","idle"],"bounds":[0,1],"match":{"referee":{"half_seconds":60}}})";
  spec.git_commit = "0123456789abcdef0123456789abcdef01234567";
  return spec;
}

}  // namespace teamtune::db::sample
