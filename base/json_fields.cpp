#include "base/json_fields.h"

#include <algorithm>

namespace teamtune::base {

std::string bounds_rule(Bounds bounds) {
  const bool low = std::isfinite(bounds.lo);
  const bool high = std::isfinite(bounds.hi);
  if (low && high) return "must be in [" + shown_number(bounds.lo) + ", " + shown_number(bounds.hi) + "]";
  if (low) return "must be a finite number >= " + shown_number(bounds.lo);
  if (high) return "must be a finite number <= " + shown_number(bounds.hi);
  return "must be a finite number";
}

JsonReader::JsonReader(const nlohmann::json& document, std::string source) : source_(std::move(source)) {
  if (!document.is_object()) throw field_error(source_, "(document)", shown_json(document), "must be a JSON object");
  levels_.push_back({&document, "", {}, {}, {}});
}

bool JsonReader::has(std::string_view key) const {
  const nlohmann::json& object = *levels_.back().object;
  const auto it = object.find(key);
  return it != object.end() && !it->is_null();
}

std::string JsonReader::path(std::string_view key) const {
  const std::string& prefix = levels_.back().prefix;
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

void JsonReader::fail(std::string_view key, std::string_view reason) const {
  const nlohmann::json& object = *levels_.back().object;
  const auto it = object.find(key);
  if (it == object.end()) throw field_error(source_, path(key), reason);
  throw field_error(source_, path(key), shown_json(*it), reason);
}

const nlohmann::json* JsonReader::find(std::string_view key, Need need) {
  Level& level = levels_.back();
  level.known.emplace_back(key);
  const auto it = level.object->find(key);
  if (it != level.object->end()) return &*it;
  if (need == kRequired && level.missing.empty()) level.missing = path(key);
  return nullptr;
}

void JsonReader::enter(const nlohmann::json& object, std::string prefix, std::string_view unknown) {
  if (!object.is_object()) throw field_error(source_, prefix, shown_json(object), "must be a JSON object");
  levels_.push_back({&object, std::move(prefix), {}, std::string(unknown), {}});
}

void JsonReader::leave() {
  check(levels_.back());
  levels_.pop_back();
}

void JsonReader::check(const Level& level) const {
  for (auto it = level.object->begin(); it != level.object->end(); ++it) {
    if (std::find(level.known.begin(), level.known.end(), it.key()) != level.known.end()) continue;
    const std::string key = level.prefix.empty() ? it.key() : level.prefix + "." + it.key();
    throw field_error(source_, key, shown_json(it.value()), level.unknown.empty() ? "unknown key" : level.unknown);
  }
  if (!level.missing.empty()) throw field_error(source_, level.missing, "missing");
}

void JsonReader::finish(std::string_view unknown) {
  Level& document = levels_.front();
  if (!unknown.empty()) document.unknown = unknown;
  check(document);
}

}  // namespace teamtune::base
