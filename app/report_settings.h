// What the report and serve commands hand reports/: the evaluator's catalogue order of
// situations and goals and the default weights (reports/ does not depend on the
// evaluator). Only in a build with reports/ (TEAMTUNE_REPORTS=ON).
#pragma once

#include "reports/report.h"

namespace teamtune::app {

// Every run, ten top trials, the catalogue order, the built-in default weights; no time.
reports::ReportOptions catalogue_report_options();

}  // namespace teamtune::app
