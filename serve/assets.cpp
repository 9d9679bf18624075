// The page assets of serve/, embedded by TEAMTUNE_EMBED (reports/embed.h); the paths come
// from serve/CMakeLists.txt.
#include "serve/assets.h"

#include "reports/embed.h"

TEAMTUNE_EMBED(serve_format_js, TEAMTUNE_SERVE_FORMAT_JS)
TEAMTUNE_EMBED(serve_runs_js, TEAMTUNE_SERVE_RUNS_JS)
TEAMTUNE_EMBED(serve_live_js, TEAMTUNE_SERVE_LIVE_JS)
TEAMTUNE_EMBED(serve_watch_js, TEAMTUNE_SERVE_WATCH_JS)
TEAMTUNE_EMBED(serve_css, TEAMTUNE_SERVE_CSS)

namespace teamtune::serve::assets {

std::string_view format_js() { return asset_serve_format_js(); }
std::string_view runs_js() { return asset_serve_runs_js(); }
std::string_view live_js() { return asset_serve_live_js(); }
std::string_view watch_js() { return asset_serve_watch_js(); }
std::string_view serve_css() { return asset_serve_css(); }

}  // namespace teamtune::serve::assets
