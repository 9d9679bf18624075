#include "measure/oracle.h"

#include <cmath>

#include "agent/situation_input.h"
#include "evaluator/evaluator.h"
#include "evaluator/kinematics.h"

namespace teamtune::measure {

using simcore::Side;

Oracle::Oracle(const agent::TeamSpec& left, const agent::TeamSpec& right, int every)
    : teams_{&left, &right}, every_(every) {}

void Oracle::decided(const simcore::Match& match, int player, const agent::DecisionReport& report) {
  const simcore::PlayerState& p = match.state().players[static_cast<std::size_t>(player)];
  const int team = simcore::index_of(p.side);
  const agent::TeamSpec& spec = *teams_[static_cast<std::size_t>(team)];
  const int decisions = match.state().tally.teams[static_cast<std::size_t>(team)].decisions;
  if (every_ <= 0 || !spec.decision_layer || decisions % every_ != 0) return;
  const evaluator::Decision truth =
      evaluator::decide(true_situation(match, player, report.previous_action, report.instant), spec.weights);
  ++samples_[static_cast<std::size_t>(team)];
  if (truth.action.code() == report.team_action) ++hits_[static_cast<std::size_t>(team)];
}

void Oracle::add_to(simcore::MatchResult& result) const {
  for (std::size_t team = 0; team < 2; ++team) {
    result.tally.teams[team].oracle_samples = samples_[team];
    result.tally.teams[team].oracle_hits = hits_[team];
  }
}

evaluator::WorldSituation true_situation(const simcore::Match& match, int player, std::int32_t previous_action,
                                         double t) {
  const simcore::PlayerState& me = match.state().players[static_cast<std::size_t>(player)];
  const Side side = me.side;
  const double ahead = t - match.time();
  evaluator::WorldSituation s = agent::situation_from_game(match.game_state_for(player), previous_action, t);
  const simcore::Physics& physics = match.physics();
  const Eigen::Vector3d ball = simcore::to_team_frame(physics.position(simcore::kBallBody), side);
  const Eigen::Vector3d ball_velocity = simcore::to_team_frame(physics.velocity(simcore::kBallBody), side);
  s.ball = evaluator::ball_after(ball.head<2>(), ball_velocity.head<2>(), ahead);
  s.ball_velocity = ball_velocity.head<2>() * std::exp(-ahead / evaluator::model::kBallRollingTau);
  s.ball_height = ball.z();
  for (int i = 0; i < match.player_count(); ++i) {
    const simcore::PlayerState& p = match.state().players[static_cast<std::size_t>(i)];
    const Eigen::Vector3d position = simcore::to_team_frame(physics.position(simcore::player_body(i)), side);
    const Eigen::Vector3d velocity = simcore::to_team_frame(physics.velocity(simcore::player_body(i)), side);
    evaluator::PlayerInfo& info = p.side == side ? s.ours[p.unum - 1] : s.theirs[p.unum - 1];
    info = {true, Eigen::Vector2d(position.head<2>() + velocity.head<2>() * ahead)};
  }
  return s;
}

}  // namespace teamtune::measure
