// The one rule every fuzz target checks: whatever bytes a parser is given, it returns or
// throws std::invalid_argument (bad input, exit 2). Any other exception, a crash, a leak
// or undefined behaviour (the sanitizers) is a bug that libFuzzer reports with the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

namespace teamtune::fuzz {

template <class Parse>
int parse_or_refuse(const std::uint8_t* data, std::size_t size, Parse parse) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    parse(text);
  } catch (const std::invalid_argument&) {
    // refused as bad input: what the parser must do with what it cannot read
  }
  return 0;
}

}  // namespace teamtune::fuzz
