#include "agent/agent.h"
#include "evaluator/situation.h"
#include "evaluator/team_action.h"

namespace teamtune::agent {

int situation_count() { return evaluator::kSituationCount; }

const char* situation_label(int situation) {
  return evaluator::situation_name(static_cast<evaluator::TacticalSituation>(situation));
}

int action_kind_count() { return evaluator::kTeamActionKinds; }

const char* action_kind_label(int kind) { return evaluator::kind_name(static_cast<evaluator::TeamActionKind>(kind)); }

}  // namespace teamtune::agent
