// The JavaScript and CSS every page inlines, compiled into the binary so a report needs
// no files beside it and never fetches anything.
#pragma once

#include <string_view>

namespace teamtune::reports::assets {

// Vega, Vega-Lite and vega-embed: their minified UMD builds from node_modules, at the
// versions pinned in package-lock.json (the build runs `npm ci`).
std::string_view vega_js();
std::string_view vega_lite_js();
std::string_view vega_embed_js();
// The versions, as pinned ("6.4.0").
std::string_view vega_version();
std::string_view vega_lite_version();
std::string_view vega_embed_version();

// Our own page code (reports/web/).
std::string_view report_js();
std::string_view report_css();
std::string_view replay_js();
std::string_view replay_css();

}  // namespace teamtune::reports::assets
