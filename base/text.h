// Text that several layers print the same way: exact numbers, hashes, shortened values.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace teamtune::base {

// The shortest text that reads back as the same double ("0.8", not 0.80000000000000004),
// so a message names exactly the value given and two different values never look alike.
std::string exact_text(double value);

// `value` with `digits` digits after the point ("0.437"), as tables and reports print it.
std::string fixed_text(double value, int digits);

// 16 lower-case hex digits, as state hashes and parameter hashes are stored and printed.
std::string hash_hex(std::uint64_t hash);
// The inverse of hash_hex; anything else throws std::invalid_argument naming `field`.
std::uint64_t parse_hash_hex(std::string_view text, std::string_view field);

// `text` cut to at most `limit` characters, ending in "..." when cut: values quoted in
// messages stay one readable line whatever the input holds.
std::string shortened(std::string_view text, std::size_t limit = 60);

}  // namespace teamtune::base
