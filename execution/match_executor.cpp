#include "execution/match_executor.h"

#include <nlohmann/json.hpp>
#include <set>

#include "measure/play_match.h"
#include "simcore/match.h"

namespace teamtune::execution {

PlayedMatch played_match(const nlohmann::json& result) {
  try {
    PlayedMatch played;
    played.score = {result.at("score").at("left").get<int>(), result.at("score").at("right").get<int>()};
    const std::string hash = result.at("hash").get<std::string>();
    std::size_t used = 0;
    played.hash = std::stoull(hash, &used, 16);
    if (used != hash.size() || hash.size() != 16) throw std::invalid_argument("hash '" + hash + "'");
    const nlohmann::json& stats = result.at("stats");
    played.stats_json = stats.dump();
    played.stats = simcore::read_stats_summary(stats);
    played.wall_seconds = result.at("wall_seconds").get<double>();
    return played;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("match result: ") + e.what());
  } catch (const std::logic_error& e) {
    throw std::invalid_argument(std::string("match result: ") + e.what());
  }
}

double default_match_timeout_seconds(const simcore::MatchConfig& config) {
  const double simulated = 2 * (config.referee.half_seconds + config.referee.wait_before_kick_off);
  return 60 + simulated / 2;
}

PlayedMatch played_match(const simcore::MatchResult& result) { return played_match(result.to_json()); }

std::vector<MatchOutcome> InProcessExecutor::play(const simcore::MatchConfig& config, std::span<const MatchTask> tasks) {
  std::vector<MatchOutcome> outcomes(tasks.size());
  std::set<int> failed_groups;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (failed_groups.count(tasks[i].group) != 0) continue;
    try {
      measure::MatchOutput output =
          measure::play_match(config, tasks[i].seed, tasks[i].left, tasks[i].right, simcore::RecordOptions{tasks[i].record});
      outcomes[i].played = played_match(output.result);
      outcomes[i].played->record = std::move(output.record);
    } catch (const std::exception& e) {
      outcomes[i].failures.push_back(tasks[i].label + ": " + e.what());
      failed_groups.insert(tasks[i].group);
    }
  }
  return outcomes;
}

}  // namespace teamtune::execution
