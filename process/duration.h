// Durations on the command line: 90s, 30m, 8h, 1h30m, 2.5h.
#pragma once

#include <string>
#include <string_view>

namespace teamtune::process {

// Seconds in `text`: one or more <number><unit> parts, unit s, m, h or d, e.g. "8h",
// "1h30m", "90s", "0.5h". Throws std::invalid_argument "<what> = '<text>': ..." when it
// is not such a duration or not > 0.
double parse_duration(std::string_view text, std::string_view what);

// The other way round, for people: "8h", "1h30m", "90s", "2m5s".
std::string format_duration(double seconds);

}  // namespace teamtune::process
