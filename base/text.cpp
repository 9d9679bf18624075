#include "base/text.h"

#include <locale.h>
#include <wchar.h>

#include <array>
#include <chrono>
#include <charconv>
#include <cstdio>
#include <cwchar>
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
  std::size_t keep = limit > 3 ? limit - 3 : 0;
  // not inside a UTF-8 character: continuation bytes are 10xxxxxx
  while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xC0) == 0x80) --keep;
  return std::string(text.substr(0, keep)) + "...";
}

namespace {

// The thread's character type switched to UTF-8 for as long as it lives, whatever locale
// the process runs in: mbrtowc and wcwidth read the thread's locale (glibc builds C.UTF-8 in).
class Utf8Locale {
 public:
  Utf8Locale() : utf8_(::newlocale(LC_CTYPE_MASK, "C.UTF-8", nullptr)) {
    if (utf8_ != nullptr) previous_ = ::uselocale(utf8_);
  }
  ~Utf8Locale() {
    if (utf8_ == nullptr) return;
    ::uselocale(previous_);
    ::freelocale(utf8_);
  }
  Utf8Locale(const Utf8Locale&) = delete;
  Utf8Locale& operator=(const Utf8Locale&) = delete;

 private:
  locale_t utf8_;
  locale_t previous_ = nullptr;
};

// Calls `character(text, width)` for each printable character of `text` (its bytes and
// its terminal width) and `escape(text)` for each control character or byte that is not
// UTF-8, with the escape that shows it.
template <class Character, class Escape>
void each_character(std::string_view text, Character character, Escape escape) {
  const Utf8Locale utf8;
  std::mbstate_t state{};
  for (std::size_t i = 0; i < text.size();) {
    wchar_t wide = 0;
    const std::size_t length = std::mbrtowc(&wide, text.data() + i, text.size() - i, &state);
    if (length == static_cast<std::size_t>(-1) || length == static_cast<std::size_t>(-2) || length == 0) {
      // not UTF-8 (or a NUL): the byte as \xNN, and decoding starts afresh after it
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(text[i]));
      escape(std::string(hex));
      state = std::mbstate_t{};
      ++i;
      continue;
    }
    const int width = ::wcwidth(wide);
    if (width < 0) {  // a control character: C0, DEL, C1
      switch (wide) {
        case L'\n': escape("\\n"); break;
        case L'\r': escape("\\r"); break;
        case L'\t': escape("\\t"); break;
        default: {
          char hex[12];
          std::snprintf(hex, sizeof hex, wide < 0x100 ? "\\x%02x" : "\\u%04x", static_cast<unsigned>(wide));
          escape(std::string(hex));
        }
      }
    } else {
      character(text.substr(i, length), static_cast<std::size_t>(width));
    }
    i += length;
  }
}

}  // namespace

std::string terminal_text(std::string_view text) {
  std::string shown;
  each_character(text, [&](std::string_view character, std::size_t) { shown += character; },
                 [&](const std::string& escaped) { shown += escaped; });
  return shown;
}

bool is_plain_text(std::string_view text) {
  bool plain = true;
  each_character(text, [](std::string_view, std::size_t) {}, [&](const std::string&) { plain = false; });
  return plain;
}

std::size_t display_width(std::string_view text) {
  std::size_t width = 0;
  each_character(text, [&](std::string_view, std::size_t columns) { width += columns; },
                 [&](const std::string& escaped) { width += escaped.size(); });
  return width;
}

std::optional<double> utc_epoch_seconds(std::string_view text) {
  // YYYY-MM-DDThh:mm:ss, then an optional fraction, then Z, and nothing else
  const auto digits = [text](std::size_t from, std::size_t count) -> std::optional<int> {
    int value = 0;
    for (std::size_t i = from; i < from + count; ++i) {
      if (i >= text.size() || text[i] < '0' || text[i] > '9') return std::nullopt;
      value = value * 10 + (text[i] - '0');
    }
    return value;
  };
  const auto separated = [text](std::size_t at, char c) { return at < text.size() && text[at] == c; };
  const auto year = digits(0, 4);
  const auto month = digits(5, 2);
  const auto day = digits(8, 2);
  const auto hour = digits(11, 2);
  const auto minute = digits(14, 2);
  const auto second = digits(17, 2);
  if (!year || !month || !day || !hour || !minute || !second || !separated(4, '-') || !separated(7, '-') ||
      !separated(10, 'T') || !separated(13, ':') || !separated(16, ':')) {
    return std::nullopt;
  }
  std::size_t at = 19;
  double fraction = 0;
  if (separated(at, '.')) {
    double scale = 0.1;
    for (++at; at < text.size() && text[at] >= '0' && text[at] <= '9'; ++at, scale /= 10) fraction += (text[at] - '0') * scale;
  }
  if (at + 1 != text.size() || text[at] != 'Z') return std::nullopt;
  const std::chrono::year_month_day date{std::chrono::year{*year}, std::chrono::month{static_cast<unsigned>(*month)},
                                         std::chrono::day{static_cast<unsigned>(*day)}};
  if (!date.ok() || *hour > 23 || *minute > 59 || *second > 60) return std::nullopt;
  const auto days = std::chrono::sys_days(date).time_since_epoch().count();
  return static_cast<double>(days) * 86400.0 + *hour * 3600.0 + *minute * 60.0 + *second + fraction;
}

}  // namespace teamtune::base
