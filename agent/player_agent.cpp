#include "agent/player_agent.h"

#include "agent/executor.h"
#include "agent/field.h"
#include "evaluator/formation.h"

namespace teamtune::agent {

Commands PlayerAgent::think(const Percept& percept) {
  world_.update(percept);
  Commands commands;
  if (percept.game.play_mode == PlayMode::kBeforeKickOff) {
    commands.set_beam(evaluator::kick_off_position(percept.game.unum, percept.game.field));
    commands.set_drive(Eigen::Vector3d::Zero());
  } else if (world_.has_seen() && world_.ball_known()) {
    action_ = decider_->decide(world_);
    commands = execute(action_, world_, kick_approach_.get());
  }
  world_.note_sent(commands);
  return commands;
}

DecisionReport PlayerAgent::decision_report() const {
  DecisionReport report = decider_->report();
  if (report.valid) report.skill = static_cast<int>(action_.kind);
  return report;
}

}  // namespace teamtune::agent
