// The git commit this binary was built from, stored with every tuning run.
#pragma once

namespace teamtune::process {

// 40 hex digits, or "" when built outside a git checkout.
const char* git_commit();

}  // namespace teamtune::process
