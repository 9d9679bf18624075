#include "agent/executor.h"

#include "agent/skills.h"

namespace teamtune::agent {

Commands execute(const evaluator::IndividualAction& action, const WorldModel& world, KickApproach* approach) {
  using evaluator::IndividualKind;
  const Skills skills(world, KickModel::calibrated(), approach);
  switch (action.kind) {
    case IndividualKind::kMoveTo: return skills.go_to(action.point);
    case IndividualKind::kIntercept: return skills.intercept();
    case IndividualKind::kKick: return skills.kick_to(action.point, action.style);
    case IndividualKind::kDribble: return skills.dribble(action.point);
    case IndividualKind::kReceive: return skills.receive(action.point);
    case IndividualKind::kMark: return skills.mark(action.unum);
    case IndividualKind::kBlock: return skills.block();
    case IndividualKind::kGoalie: return skills.goalie();
  }
  return {};
}

}  // namespace teamtune::agent
