// Writing self-contained HTML safely: every piece of user data (run names, team names,
// anything read from a database or a match record) goes through one of these.
#pragma once

#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

namespace teamtune::reports {

// Text for element content and quoted attribute values: & < > " ' become entities.
std::string escape_html(std::string_view text);

// JSON for a <script type="application/json"> data island, read back with
// JSON.parse(element.textContent). Every < > & is written as a \u escape, so no value
// can end the script element or open a comment; invalid UTF-8 becomes U+FFFD.
std::string script_json(const nlohmann::json& value);

// Third-party or own JavaScript inlined into a <script> element: the < of "</script" and
// "<!--" (which would end or derail the element) is written as \x3c, which means the same
// inside the string, template and regular-expression literals such text can occur in.
std::string inline_script(std::string_view code);

}  // namespace teamtune::reports
