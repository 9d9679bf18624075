// Text that several layers print the same way: exact numbers, hashes, shortened values.
#pragma once

#include <cstdint>
#include <optional>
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

// `text` cut to at most `limit` bytes (never inside a UTF-8 character), ending in "..."
// when cut: values quoted in messages stay one readable line whatever the input holds.
std::string shortened(std::string_view text, std::size_t limit = 60);

// `text` as a terminal may be given it: control characters (C0, DEL, C1) as escapes
// (\n, \r, \t, \x1b, \u0085) and bytes that are not UTF-8 as \xNN, so that a name
// can neither break a table's line nor send the terminal an escape sequence.
std::string terminal_text(std::string_view text);
// Whether `text` is UTF-8 without control characters (terminal_text leaves it as it is):
// what a name teamtune stores and prints must be.
bool is_plain_text(std::string_view text);
// The columns a terminal gives terminal_text(text): a wide (East Asian) character 2, a
// combining mark 0, an escape its length. Tables pad by it, not by bytes.
std::size_t display_width(std::string_view text);

// Seconds since the epoch of a UTC time as SQLite writes it ("2026-12-14T17:21:04.123Z",
// the fraction optional); nullopt for any other text.
std::optional<double> utc_epoch_seconds(std::string_view text);

}  // namespace teamtune::base
