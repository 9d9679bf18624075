#include "base/text.h"

#include <array>
#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace teamtune::base {

std::string exact_text(double value) {
  std::array<char, 32> text{};
  const auto end = std::to_chars(text.data(), text.data() + text.size(), value).ptr;
  return std::string(text.data(), end);
}

std::string fixed_text(double value, int digits) {
  std::array<char, 64> text{};
  std::snprintf(text.data(), text.size(), "%.*f", digits, value);
  return text.data();
}

std::string hash_hex(std::uint64_t hash) {
  std::array<char, 17> text{};
  std::snprintf(text.data(), text.size(), "%016llx", static_cast<unsigned long long>(hash));
  return text.data();
}

std::uint64_t parse_hash_hex(std::string_view text, std::string_view field) {
  std::uint64_t hash = 0;
  bool valid = text.size() == 16;
  for (char c : text) {
    const bool digit = c >= '0' && c <= '9';
    const bool letter = c >= 'a' && c <= 'f';
    valid = valid && (digit || letter);
    hash = (hash << 4) | static_cast<std::uint64_t>(digit ? c - '0' : letter ? c - 'a' + 10 : 0);
  }
  if (!valid) {
    throw std::invalid_argument(std::string(field) + " = \"" + shortened(text) + "\": not 16 lower-case hex digits");
  }
  return hash;
}

std::string shortened(std::string_view text, std::size_t limit) {
  if (text.size() <= limit) return std::string(text);
  const std::size_t keep = limit > 3 ? limit - 3 : 0;
  return std::string(text.substr(0, keep)) + "...";
}

}  // namespace teamtune::base
