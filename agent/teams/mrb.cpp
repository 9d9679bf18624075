#include "agent/teams/mrb.h"

#include <cmath>

#include "agent/situation_input.h"

namespace teamtune::agent {

double decision_instant(double action_time) {
  // the tolerance keeps an action time that is a multiple of the period on its own instant
  return kDecisionPeriod * std::ceil(action_time / kDecisionPeriod - 1e-6);
}

evaluator::WorldSituation world_situation(const WorldModel& world, std::int32_t previous_action, double t) {
  const GameState& game = world.game();
  evaluator::WorldSituation s = situation_from_game(game, previous_action, t);
  const Eigen::Vector3d ball = world.ball_position_at(t);
  s.ball = ball.head<2>();
  s.ball_height = ball.z();
  s.ball_velocity = world.ball_velocity_at(t);
  for (int unum = 1; unum <= game.players_per_team; ++unum) {
    evaluator::PlayerInfo& mine = s.ours[unum - 1];
    if (unum == game.unum) {
      mine = {true, world.self_position_at(t)};
    } else if (const PlayerEstimate& e = world.teammate(unum); e.known) {
      mine = {true, e.position_at(t)};
    }
    if (const PlayerEstimate& e = world.opponent(unum); e.known) s.theirs[unum - 1] = {true, e.position_at(t)};
  }
  return s;
}

evaluator::IndividualAction MrbDecider::decide(const WorldModel& world) {
  const double instant = decision_instant(world.action_time());
  const evaluator::WorldSituation s = world_situation(world, report_.team_action, instant);
  report_.previous_action = report_.team_action;
  report_.valid = true;
  report_.time = world.now();
  report_.instant = instant;
  if (world.game().unum == 1) {
    // The goalie plays its own part whatever the team chose, so it only classifies the
    // situation (for the record) and takes no team action: rating the candidates would
    // change nothing it does, and cost a tenth of the team's decisions.
    decision_ = {};
    decision_.ball = evaluator::analyse_ball(s);
    decision_.situation = evaluator::classify(s, decision_.ball);
    report_.situation = static_cast<int>(decision_.situation);
    report_.team_action = -1;
    report_.action_kind = -1;
    return evaluator::IndividualAction::goalie();
  }
  decision_ = evaluator::decide(s, weights_);
  report_.situation = static_cast<int>(decision_.situation);
  report_.team_action = decision_.action.code();
  report_.action_kind = static_cast<int>(decision_.action.kind);
  return evaluator::individual_action(decision_.action, decision_.situation, world.game().unum, s);
}

}  // namespace teamtune::agent
