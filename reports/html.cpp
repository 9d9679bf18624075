#include "reports/html.h"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>

namespace teamtune::reports {
namespace {

bool starts_with_ignoring_case(std::string_view text, std::size_t at, std::string_view lower) {
  if (text.size() - at < lower.size()) return false;
  for (std::size_t i = 0; i < lower.size(); ++i) {
    char c = text[at + i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != lower[i]) return false;
  }
  return true;
}

}  // namespace

std::string escape_html(std::string_view text) {
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string script_json(const nlohmann::json& value) {
  const std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + 64);
  // outside strings JSON has none of these characters, so escaping them everywhere is exact
  for (const char c : text) {
    switch (c) {
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default: out += c;
    }
  }
  return out;
}

std::string inline_script(std::string_view code) {
  std::string out;
  out.reserve(code.size() + 64);
  std::size_t copied = 0;  // code before this is in out
  for (std::size_t i = code.find('<'); i != std::string_view::npos; i = code.find('<', i + 1)) {
    if (starts_with_ignoring_case(code, i, "</script") || starts_with_ignoring_case(code, i, "<!--")) {
      out.append(code.substr(copied, i - copied));
      out += "\\x3c";
      copied = i + 1;
    }
  }
  out.append(code.substr(copied));
  return out;
}

}  // namespace teamtune::reports
