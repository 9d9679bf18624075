#include "measure/match_record.h"

#include <stdexcept>
#include <string>

#include "evaluator/individual_action.h"
#include "evaluator/situation.h"
#include "evaluator/team_action.h"

namespace teamtune::measure {

nlohmann::json match_record(const simcore::Match& match, const simcore::MatchResult& result) {
  const simcore::MatchRecorder* recorder = match.recorder();
  if (recorder == nullptr) throw std::logic_error("match_record: the match was played without a recorder");
  const simcore::MatchConfig& config = match.config();
  nlohmann::json header{{"seed", match.seed()},
                        {"teams", {{"left", match.team_name(simcore::Side::kLeft)},
                                   {"right", match.team_name(simcore::Side::kRight)}}},
                        {"field", {{"length", result.field_length},
                                   {"width", result.field_width},
                                   {"goal_width", config.field.goal_width},
                                   {"goal_depth", config.field.goal_depth},
                                   {"penalty_area_depth", config.field.penalty_area_depth},
                                   {"penalty_area_width", config.field.penalty_area_width},
                                   {"player_radius", config.player.radius},
                                   {"ball_radius", config.ball.radius}}},
                        {"players_per_team", config.player.per_team},
                        {"step", config.physics.step},
                        {"config", config.to_json()}};
  header["situations"] = nlohmann::json::array();
  for (int s = 0; s < evaluator::kSituationCount; ++s) {
    header["situations"].push_back(evaluator::situation_name(static_cast<evaluator::TacticalSituation>(s)));
  }
  header["action_kinds"] = nlohmann::json::array();
  for (int k = 0; k < evaluator::kTeamActionKinds; ++k) {
    header["action_kinds"].push_back(evaluator::kind_name(static_cast<evaluator::TeamActionKind>(k)));
  }
  header["skills"] = nlohmann::json::array();
  for (int k = 0; k < evaluator::kIndividualKinds; ++k) {
    header["skills"].push_back(evaluator::individual_kind_name(static_cast<evaluator::IndividualKind>(k)));
  }
  nlohmann::json names = nlohmann::json::object();
  for (const std::int32_t code : recorder->team_actions()) {
    names[std::to_string(code)] = evaluator::TeamAction::from_code(code).name();
  }
  header["team_actions"] = names;
  return recorder->to_json(header, result);
}

}  // namespace teamtune::measure
