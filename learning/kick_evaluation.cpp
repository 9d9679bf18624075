#include "learning/kick_evaluation.h"

#include <nlohmann/json.hpp>

#include "learning/kick_learning.h"

namespace teamtune::learning {

nlohmann::json KickEvaluationRow::to_json() const {
  nlohmann::json out{{"ball", ball()}, {"noise", noise}, {"hand_coded", hand_coded.to_json()}};
  if (learned) out["learned"] = learned->to_json();
  if (hand_coded_floor) out["hand_coded"]["floor_mean_time"] = *hand_coded_floor;
  if (learned_floor) out["learned"]["floor_mean_time"] = *learned_floor;
  return out;
}

std::vector<KickEvaluationRow> evaluate_kick_rows(const std::shared_ptr<const agent::KickPolicy>& policy,
                                                  std::uint64_t seed, int episodes,
                                                  const KickEvaluationProgress& progress) {
  std::vector<KickEvaluationRow> rows;
  for (const double noise : {1.0, 10.0}) {
    for (const bool still : {true, false}) {
      KickEvaluationRow row;
      row.still = still;
      row.noise = noise;
      if (progress) progress(row);
      KickTaskConfig config;
      config.still = still;
      config.noise = noise;
      const std::vector<KickEpisode> hand_coded = evaluate_hand_coded_kick(config, seed, episodes);
      row.hand_coded = summarise(hand_coded);
      if (still) row.hand_coded_floor = mean_still_kick_floor(config, seed, hand_coded);
      if (policy) {
        const std::vector<KickEpisode> learned = evaluate_kick_policy(config, policy, seed, episodes);
        row.learned = summarise(learned);
        if (still) row.learned_floor = mean_still_kick_floor(config, seed, learned);
      }
      rows.push_back(row);
    }
  }
  return rows;
}

}  // namespace teamtune::learning
