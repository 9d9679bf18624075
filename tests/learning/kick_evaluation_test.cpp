// The kick task's evaluation (learning/kick_evaluation.h): four rows on the same starts,
// the learned approach beside the hand-coded one when there is a policy, floors for the
// still balls.
#include "learning/kick_evaluation.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "learning/kick_learning.h"

namespace teamtune::learning {
namespace {

constexpr int kEpisodes = 3;

KickTaskConfig task(bool still, double noise) {
  KickTaskConfig config;
  config.still = still;
  config.noise = noise;
  return config;
}

void expect_same(const KickSummary& a, const KickSummary& b, const std::string& what) {
  EXPECT_EQ(a.to_json(), b.to_json()) << what;
}

TEST(KickEvaluationTest, FourRowsOfTheHandCodedSkillOnTheSeedsStarts) {
  std::vector<std::string> told;
  const std::vector<KickEvaluationRow> rows =
      evaluate_kick_rows(nullptr, 5, kEpisodes, [&told](const KickEvaluationRow& row) {
        told.push_back(std::string(row.ball()) + " x" + std::to_string(static_cast<int>(row.noise)));
      });
  EXPECT_EQ(told, (std::vector<std::string>{"still x1", "rolling x1", "still x10", "rolling x10"}));
  ASSERT_EQ(rows.size(), 4U);
  for (const KickEvaluationRow& row : rows) {
    const std::string what = std::string(row.ball()) + " x" + std::to_string(row.noise);
    const std::vector<KickEpisode> episodes = evaluate_hand_coded_kick(task(row.still, row.noise), 5, kEpisodes);
    expect_same(row.hand_coded, summarise(episodes), what);
    EXPECT_EQ(row.hand_coded.episodes, kEpisodes) << what;
    EXPECT_FALSE(row.learned) << what;
    EXPECT_FALSE(row.learned_floor) << what;
    if (row.still) {
      ASSERT_TRUE(row.hand_coded_floor) << what;
      EXPECT_EQ(*row.hand_coded_floor, mean_still_kick_floor(task(true, row.noise), 5, episodes)) << what;
    } else {
      EXPECT_FALSE(row.hand_coded_floor) << what;
    }
    const nlohmann::json json = row.to_json();
    EXPECT_EQ(json["ball"], row.ball());
    EXPECT_FALSE(json.contains("learned"));
    EXPECT_EQ(json["hand_coded"].contains("floor_mean_time"), row.still) << what;
  }
}

TEST(KickEvaluationTest, APolicyPlaysTheSameStartsBesideTheHandCodedSkill) {
  const std::shared_ptr<const agent::KickPolicy> policy = agent::builtin_kick_policy();
  const std::vector<KickEvaluationRow> rows = evaluate_kick_rows(policy, 5, kEpisodes);
  ASSERT_EQ(rows.size(), 4U);
  const KickEvaluationRow& still = rows[0];
  ASSERT_TRUE(still.learned);
  const std::vector<KickEpisode> learned = evaluate_kick_policy(task(true, 1), policy, 5, kEpisodes);
  expect_same(*still.learned, summarise(learned), "still x1, learned");
  ASSERT_TRUE(still.learned_floor);
  EXPECT_EQ(*still.learned_floor, mean_still_kick_floor(task(true, 1), 5, learned));
  EXPECT_TRUE(still.to_json()["learned"].contains("floor_mean_time"));
  EXPECT_TRUE(rows[1].learned);
  EXPECT_FALSE(rows[1].learned_floor) << "a rolling ball has no floor";
}

}  // namespace
}  // namespace teamtune::learning
