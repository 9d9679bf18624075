// The page assets, embedded by TEAMTUNE_EMBED (reports/embed.h); the paths come from
// reports/CMakeLists.txt.
#include "reports/assets.h"

#include "reports/embed.h"

TEAMTUNE_EMBED(vega, TEAMTUNE_VEGA_JS)
TEAMTUNE_EMBED(vega_lite, TEAMTUNE_VEGA_LITE_JS)
TEAMTUNE_EMBED(vega_embed, TEAMTUNE_VEGA_EMBED_JS)
TEAMTUNE_EMBED(report_js, TEAMTUNE_REPORT_JS)
TEAMTUNE_EMBED(report_css, TEAMTUNE_REPORT_CSS)
TEAMTUNE_EMBED(replay_js, TEAMTUNE_REPLAY_JS)
TEAMTUNE_EMBED(replay_css, TEAMTUNE_REPLAY_CSS)

namespace teamtune::reports::assets {

std::string_view vega_js() { return asset_vega(); }
std::string_view vega_lite_js() { return asset_vega_lite(); }
std::string_view vega_embed_js() { return asset_vega_embed(); }
std::string_view vega_version() { return TEAMTUNE_VEGA_VERSION; }
std::string_view vega_lite_version() { return TEAMTUNE_VEGA_LITE_VERSION; }
std::string_view vega_embed_version() { return TEAMTUNE_VEGA_EMBED_VERSION; }
std::string_view report_js() { return asset_report_js(); }
std::string_view report_css() { return asset_report_css(); }
std::string_view replay_js() { return asset_replay_js(); }
std::string_view replay_css() { return asset_replay_css(); }

}  // namespace teamtune::reports::assets
