#include "app/report_settings.h"

#include "evaluator/goal_functions.h"
#include "evaluator/situation.h"
#include "evaluator/weights.h"

namespace teamtune::app {

reports::ReportOptions catalogue_report_options() {
  reports::ReportOptions report;
  reports::ReferenceWeights defaults;
  defaults.source = "the built-in default weights (team mrb, evaluator/data/default_weights.json)";
  for (int s = 0; s < evaluator::kSituationCount; ++s) {
    const auto situation = static_cast<evaluator::TacticalSituation>(s);
    report.situation_order.emplace_back(evaluator::situation_name(situation));
    for (int g = 0; g < evaluator::kGoalCount; ++g) {
      const auto goal = static_cast<evaluator::GoalId>(g);
      if (s == 0) report.goal_order.emplace_back(evaluator::goal_name(goal));
      defaults.values.push_back(
          {evaluator::situation_name(situation), evaluator::goal_name(goal), evaluator::Weights::defaults().get(situation, goal)});
    }
  }
  report.default_weights = std::move(defaults);
  return report;
}

}  // namespace teamtune::app
