// One list of a file format's fields serves reading, writing and the unknown-key check,
// so the three cannot disagree. Every config and file format of teamtune is written this
// way (docs/FILE-FORMATS.md): the match config, weights, the run config, the learning
// configs and the approach policy.
//
// A format lists its members once, as a function template over the binder:
//
//   template <class Fields, class Config>  // Config is T (reading) or const T (writing)
//   void bind(Fields& f, Config& c) {
//     f.field("radius", c.radius, base::Bounds{0.01, 1.0});
//     f.section("noise", [&] { f.field("level", c.noise.level); });
//   }
//
// JsonReader fills a config from a document: an absent optional member keeps its
// default; a value of the wrong type or out of bounds throws at once; unknown keys and
// absent required members are reported when the object that holds them is finished,
// unknown keys first (a misspelt key is also a missing one, and its spelling is the more
// useful message). Every error is base::field_error: "<source>: <dotted key> = <value>:
// <reason>". JsonWriter writes the same members.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "base/field_error.h"

namespace teamtune::base {

enum class Need : bool { kOptional, kRequired };
inline constexpr Need kOptional = Need::kOptional;
inline constexpr Need kRequired = Need::kRequired;

// The closed range a number must lie in, in the field's own unit.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};
// "must be in [lo, hi]", "must be a number >= lo", ...: the rule a value broke.
std::string bounds_rule(Bounds bounds);

namespace json_detail {
template <class T>
inline constexpr bool is_optional = false;
template <class T>
inline constexpr bool is_optional<std::optional<T>> = true;
template <class T>
inline constexpr bool is_vector = false;
template <class T>
inline constexpr bool is_vector<std::vector<T>> = true;
template <class T>
inline constexpr bool is_array = false;
template <class T, std::size_t N>
inline constexpr bool is_array<std::array<T, N>> = true;
}  // namespace json_detail

class JsonReader {
 public:
  static constexpr bool kReading = true;

  // `document` must be a JSON object; `source` names it in errors (e.g. the file path).
  JsonReader(const nlohmann::json& document, std::string source);

  // A member: bool, an integer, a floating-point number, std::string, std::optional of
  // one (null or absent: empty), or a std::vector / std::array of those.
  template <class T>
  void field(std::string_view key, T& value, Need need = kOptional) {
    field(key, value, Bounds{}, need);
  }
  template <class T>
  void field(std::string_view key, T& value, Bounds bounds, Need need = kOptional) {
    if (const nlohmann::json* member = find(key, need)) decode(*member, value, bounds, path(key));
  }

  // A member that must hold exactly `expected` (a format name, a version).
  template <class T>
  void constant(std::string_view key, const T& expected, std::string_view reason) {
    const nlohmann::json* member = find(key, kRequired);
    if (member == nullptr) return;
    T value{};
    decode(*member, value, Bounds{}, path(key));
    if (value != expected) throw field_error(source_, path(key), shown_json(*member), reason);
  }

  // A member object whose members `members()` lists. `unknown` is the reason given for
  // its unknown keys (default "unknown key").
  template <class F>
  void section(std::string_view key, F&& members, Need need = kOptional, std::string_view unknown = {}) {
    const nlohmann::json* member = find(key, need);
    if (member == nullptr) return;
    enter(*member, path(key), unknown);
    members();
    leave();
  }

  // A member array of objects, each listed by `members(item)`.
  template <class T, class F>
  void items(std::string_view key, std::vector<T>& list, F&& members, Need need = kOptional) {
    const nlohmann::json* member = find(key, need);
    if (member == nullptr) return;
    if (!member->is_array()) throw field_error(source_, path(key), shown_json(*member), "must be an array");
    list.assign(member->size(), T{});
    for (std::size_t i = 0; i < member->size(); ++i) {
      enter((*member)[i], path(key) + "[" + std::to_string(i) + "]", {});
      members(list[i]);
      leave();
    }
  }

  // A member the caller reads itself (nullptr when absent); it counts as known.
  const nlohmann::json* raw(std::string_view key, Need need = kOptional) { return find(key, need); }
  // Whether the member is present and not null.
  bool has(std::string_view key) const;

  // The dotted key of a member of the object being read, for messages.
  std::string path(std::string_view key) const;
  const std::string& source() const { return source_; }
  // Throws field_error for `key` of the object being read, quoting its value if present.
  [[noreturn]] void fail(std::string_view key, std::string_view reason) const;

  // Ends the document: its unknown keys, then an absent required member, throw.
  void finish(std::string_view unknown = {});

 private:
  struct Level {
    const nlohmann::json* object = nullptr;
    std::string prefix;              // dotted key of the object ("" for the document)
    std::vector<std::string> known;  // keys the format has asked for
    std::string unknown;             // the reason for unknown keys
    std::string missing;             // the first absent required member's dotted key
  };

  const nlohmann::json* find(std::string_view key, Need need);
  void enter(const nlohmann::json& object, std::string prefix, std::string_view unknown);
  void leave();
  void check(const Level& level) const;

  template <class T>
  void decode(const nlohmann::json& value, T& out, Bounds bounds, const std::string& key) const;

  std::string source_;
  std::vector<Level> levels_;
};

class JsonWriter {
 public:
  static constexpr bool kReading = false;

  JsonWriter() : document_(nlohmann::json::object()) { current_.push_back(&document_); }

  template <class T>
  void field(std::string_view key, const T& value, Need = kOptional) {
    member(key) = encode(value);
  }
  template <class T>
  void field(std::string_view key, const T& value, Bounds, Need = kOptional) {
    member(key) = encode(value);
  }
  template <class T>
  void constant(std::string_view key, const T& expected, std::string_view) {
    member(key) = expected;
  }
  template <class F>
  void section(std::string_view key, F&& members, Need = kOptional, std::string_view = {}) {
    nlohmann::json& object = member(key) = nlohmann::json::object();
    current_.push_back(&object);
    members();
    current_.pop_back();
  }
  template <class T, class F>
  void items(std::string_view key, const std::vector<T>& list, F&& members, Need = kOptional) {
    nlohmann::json& array = member(key) = nlohmann::json::array();
    for (const T& item : list) {
      nlohmann::json& object = array.emplace_back(nlohmann::json::object());
      current_.push_back(&object);
      members(item);
      current_.pop_back();
    }
  }
  // A member whose value the caller makes (a derived value, a document of its own).
  void put(std::string_view key, nlohmann::json value) { member(key) = std::move(value); }

  nlohmann::json document() && { return std::move(document_); }

 private:
  nlohmann::json& member(std::string_view key) { return (*current_.back())[std::string(key)]; }
  template <class T>
  static nlohmann::json encode(const T& value) {
    if constexpr (requires { value.has_value(); *value; }) {
      return value ? encode(*value) : nlohmann::json(nullptr);
    } else {
      return nlohmann::json(value);
    }
  }

  nlohmann::json document_;
  std::vector<nlohmann::json*> current_;
};

// A whole document of a format whose member list is `bind_fields(JsonReader&, T&)` and
// `bind_fields(JsonWriter&, const T&)` (found by argument-dependent lookup). Reading
// starts from `value` (the defaults) and ends with the unknown-key and missing-member
// checks; `unknown` is the reason given for unknown top-level keys.
template <class T>
T read_document(const nlohmann::json& document, const std::string& source, T value = T{},
                std::string_view unknown = {}) {
  JsonReader reader(document, source);
  bind_fields(reader, value);
  reader.finish(unknown);
  return value;
}

template <class T>
nlohmann::json write_document(const T& value) {
  JsonWriter writer;
  bind_fields(writer, value);
  return std::move(writer).document();
}

template <class T>
void JsonReader::decode(const nlohmann::json& value, T& out, Bounds bounds, const std::string& key) const {
  const auto wrong = [&](std::string_view reason) { return field_error(source_, key, shown_json(value), reason); };
  if constexpr (json_detail::is_optional<T>) {
    if (value.is_null()) {
      out.reset();
    } else {
      typename T::value_type inner{};
      decode(value, inner, bounds, key);
      out = std::move(inner);
    }
  } else if constexpr (json_detail::is_vector<T> || json_detail::is_array<T>) {
    if (!value.is_array()) throw wrong("must be an array");
    if constexpr (json_detail::is_array<T>) {
      if (value.size() != std::tuple_size_v<T>) {
        throw wrong("must be an array of " + std::to_string(std::tuple_size_v<T>) + " values");
      }
    } else {
      out.assign(value.size(), typename T::value_type{});
    }
    for (std::size_t i = 0; i < value.size(); ++i) decode(value[i], out[i], bounds, key + "[" + std::to_string(i) + "]");
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!value.is_boolean()) throw wrong("must be true or false");
    out = value.get<bool>();
  } else if constexpr (std::is_integral_v<T>) {
    if (!value.is_number_integer()) throw wrong(std::is_unsigned_v<T> ? "must be a non-negative integer" : "must be an integer");
    if constexpr (std::is_unsigned_v<T>) {
      if (!value.is_number_unsigned()) throw wrong("must be a non-negative integer");
      const auto number = value.get<std::uint64_t>();
      if (number > std::numeric_limits<T>::max()) throw wrong("is out of range");
      out = static_cast<T>(number);
    } else {
      if (value.is_number_unsigned() &&
          value.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) {
        throw wrong("is out of range");
      }
      const auto number = value.get<std::int64_t>();
      if (number < std::numeric_limits<T>::min() || number > std::numeric_limits<T>::max()) throw wrong("is out of range");
      out = static_cast<T>(number);
    }
    if (static_cast<double>(out) < bounds.lo || static_cast<double>(out) > bounds.hi) throw wrong(bounds_rule(bounds));
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!value.is_number()) throw wrong("must be a number");
    const double number = value.get<double>();
    if (!std::isfinite(number) || number < bounds.lo || number > bounds.hi) throw wrong(bounds_rule(bounds));
    out = static_cast<T>(number);
  } else {
    static_assert(std::is_same_v<T, std::string>, "a JSON field is a bool, a number, a string or a list of them");
    if (!value.is_string()) throw wrong("must be a string");
    out = value.get<std::string>();
  }
}

}  // namespace teamtune::base
