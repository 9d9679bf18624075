// Whether this teamtune has reports/, and what a build without it says. The CMake option
// TEAMTUNE_REPORTS (default ON) builds reports/, which inlines the npm packages pinned in
// package-lock.json and so needs node, npm and node_modules to configure; OFF builds the rest
// from Debian's C++ packages alone (cluster compute nodes: docs/ARCHITECTURE.md). Header-only,
// so that a build without the library can include it; app/CMakeLists.txt defines
// TEAMTUNE_REPORTS to 0 or 1 for the command files that do.
#pragma once

#include <stdexcept>
#include <string>

#ifndef TEAMTUNE_REPORTS
#error "TEAMTUNE_REPORTS is not defined: app/CMakeLists.txt defines it to 0 or 1 for the files that include this"
#endif

namespace teamtune::reports {

// The refusal of `command` (e.g. "report", "match --replay") in a build without reports/: an
// std::invalid_argument, which the teamtune command prints as one line and exits 2 on (bad
// usage: the binary cannot do what was asked, and nothing has been done).
inline std::invalid_argument no_report_support(const std::string& command) {
  return std::invalid_argument(command +
                               ": this teamtune was built without report support (CMake option TEAMTUNE_REPORTS=OFF); "
                               "build with -DTEAMTUNE_REPORTS=ON (needs node and npm) to write reports and replays");
}

}  // namespace teamtune::reports
