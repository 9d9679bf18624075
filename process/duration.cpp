#include "process/duration.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace teamtune::process {

double parse_duration(std::string_view text, std::string_view what) {
  auto fail = [&](const char* reason) -> double {
    throw std::invalid_argument(std::string(what) + " = '" + std::string(text) + "': " + reason +
                                " (a duration like 90s, 30m, 8h or 1h30m)");
  };
  if (text.empty()) return fail("empty");
  double total = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t start = i;
    while (i < text.size() && ((text[i] >= '0' && text[i] <= '9') || text[i] == '.')) ++i;
    if (i == start) return fail("expected a number");
    if (i == text.size()) return fail("a unit (s, m, h or d) must follow the number");
    const std::string number(text.substr(start, i - start));
    char* end = nullptr;
    const double value = std::strtod(number.c_str(), &end);
    if (end != number.c_str() + number.size()) return fail("not a number");
    double unit = 0;
    switch (text[i]) {
      case 's': unit = 1; break;
      case 'm': unit = 60; break;
      case 'h': unit = 3600; break;
      case 'd': unit = 86400; break;
      default: return fail("unknown unit");
    }
    ++i;
    total += value * unit;
  }
  if (!(std::isfinite(total) && total > 0)) return fail("must be longer than 0 s");
  return total;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  auto whole = static_cast<long long>(std::llround(seconds));
  if (whole < 60) return std::to_string(whole) + "s";
  const long long hours = whole / 3600;
  const long long minutes = (whole % 3600) / 60;
  const long long rest = whole % 60;
  std::string text;
  if (hours > 0) text += std::to_string(hours) + "h";
  if (minutes > 0) text += std::to_string(minutes) + "m";
  if (hours == 0 && rest > 0) text += std::to_string(rest) + "s";
  return text.empty() ? "0s" : text;
}

}  // namespace teamtune::process
