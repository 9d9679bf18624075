#include "base/field_error.h"

#include <nlohmann/json.hpp>

#include "base/text.h"

namespace teamtune::base {
namespace {

std::string joined(std::string_view source, std::string_view key) {
  std::string text(source);
  if (!key.empty()) {
    if (!text.empty()) text += ": ";
    text += key;
  }
  return text;
}

}  // namespace

std::invalid_argument field_error(std::string_view source, std::string_view key, std::string_view value,
                                  std::string_view reason) {
  std::string text = joined(source, key);
  text += key.empty() ? (text.empty() ? "" : ": ") : " = ";
  text += shortened(value);
  text += ": ";
  text += reason;
  return std::invalid_argument(text);
}

std::invalid_argument field_error(std::string_view source, std::string_view key, std::string_view reason) {
  std::string text = joined(source, key);
  if (!text.empty()) text += ": ";
  text += reason;
  return std::invalid_argument(text);
}

std::string shown_json(const nlohmann::json& value) {
  // a long string is cut before it is quoted, not after: dump() would copy all of it
  if (value.is_string()) {
    return shortened(nlohmann::json(shortened(value.get_ref<const std::string&>(), 80))
                         .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  }
  return shortened(value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

std::string shown_number(double value) { return exact_text(value); }

void check_plain_name(std::string_view flag, std::string_view name, std::string_view what) {
  if (is_plain_text(name)) return;
  throw field_error("", flag, "\"" + shortened(terminal_text(name)) + "\"",
                    "a " + std::string(what) + " must be UTF-8 text without control characters (line breaks, tabs, "
                    "escapes)");
}

}  // namespace teamtune::base
