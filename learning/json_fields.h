// Reading the members of one JSON object with errors that name the source, key and value
// at fault, so that a bad file can be fixed from the message alone. Internal to learning/.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace teamtune::learning {

[[noreturn]] inline void throw_field_error(const std::string& source, const std::string& key,
                                           const std::string& value, const std::string& reason) {
  throw std::invalid_argument(source + ": " + key + " = " + value + ": " + reason);
}

[[noreturn]] inline void throw_field_error(const std::string& source, const std::string& key, double value,
                                           const std::string& reason) {
  std::ostringstream text;
  text << value;
  throw_field_error(source, key, text.str(), reason);
}

inline std::string describe_json(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

// The members of `object`; `prefix` (e.g. "noise.") is put before keys in messages.
class JsonFields {
 public:
  JsonFields(const nlohmann::json& object, std::string source, std::string prefix)
      : object_(object), source_(std::move(source)), prefix_(std::move(prefix)) {
    if (!object_.is_object()) {
      throw_field_error(source_, prefix_.empty() ? "(document)" : prefix_.substr(0, prefix_.size() - 1),
                        describe_json(object_), "must be a JSON object");
    }
  }

  // Reads `key` into `field` if present (numbers, integers, booleans, strings).
  template <class T>
  void read(const std::string& key, T& field) {
    const nlohmann::json* value = find(key);
    if (value == nullptr) return;
    if constexpr (std::is_same_v<T, bool>) {
      if (!value->is_boolean()) fail(key, *value, "must be true or false");
      field = value->get<bool>();
    } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
      if (!value->is_number_unsigned()) fail(key, *value, "must be a non-negative integer");
      field = value->get<T>();
    } else if constexpr (std::is_integral_v<T>) {
      if (!value->is_number_integer()) fail(key, *value, "must be an integer");
      if (value->is_number_unsigned() && value->get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<T>::max())) {
        fail(key, *value, "is too large");
      }
      const auto number = value->get<std::int64_t>();
      if (number < std::numeric_limits<T>::min() || number > std::numeric_limits<T>::max()) {
        fail(key, *value, "is out of range");
      }
      field = static_cast<T>(number);
    } else if constexpr (std::is_floating_point_v<T>) {
      if (!value->is_number()) fail(key, *value, "must be a number");
      field = value->get<T>();
    } else {
      if (!value->is_string()) fail(key, *value, "must be a string");
      field = value->get<T>();
    }
  }

  // The member `key` if present: it must be an object.
  const nlohmann::json* object(const std::string& key) {
    const nlohmann::json* value = find(key);
    if (value != nullptr && !value->is_object()) fail(key, *value, "must be a JSON object");
    return value;
  }

  // The member `key`, which must be present.
  const nlohmann::json& required(const std::string& key) {
    const nlohmann::json* value = find(key);
    if (value == nullptr) throw_field_error(source_, prefix_ + key, "(missing)", "is required");
    return *value;
  }

  [[noreturn]] void fail(const std::string& key, const nlohmann::json& value, const std::string& reason) const {
    throw_field_error(source_, prefix_ + key, describe_json(value), reason);
  }

  void reject_unknown() const {
    for (const auto& [key, value] : object_.items()) {
      if (seen_.count(key) == 0) fail(key, value, "unknown key");
    }
  }

 private:
  const nlohmann::json* find(const std::string& key) {
    seen_.insert(key);
    const auto it = object_.find(key);
    return it == object_.end() ? nullptr : &*it;
  }

  const nlohmann::json& object_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> seen_;
};

}  // namespace teamtune::learning
