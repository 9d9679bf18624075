// The JavaScript and CSS of teamtune serve's own pages (serve/web/), compiled into the
// binary like the report's (reports/assets.h).
#pragma once

#include <string_view>

namespace teamtune::serve::assets {

std::string_view format_js(); // what the scripts print alike; inlined before each
std::string_view runs_js();   // the runs page: polls /api/runs
std::string_view live_js();   // a run page: follows the run while it is written
std::string_view watch_js();  // a match's page: follows its replay, then opens it
std::string_view serve_css(); // what the pages add to the report's style

}  // namespace teamtune::serve::assets
