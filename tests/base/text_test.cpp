#include "base/text.h"

#include <gtest/gtest.h>

#include <charconv>
#include <limits>
#include <string>

namespace teamtune::base {
namespace {

TEST(Text, ExactTextReadsBackAsTheSameDouble) {
  EXPECT_EQ(exact_text(0.8), "0.8");
  EXPECT_EQ(exact_text(0.15000000000000002), "0.15000000000000002");
  const double tiny = std::numeric_limits<double>::denorm_min();
  const std::string text = exact_text(tiny);
  double back = 0;
  std::from_chars(text.data(), text.data() + text.size(), back);
  EXPECT_EQ(back, tiny) << text;
}

TEST(Text, HashHexRoundTrips) {
  EXPECT_EQ(hash_hex(0x66677e8ea897a0d4ULL), "66677e8ea897a0d4");
  EXPECT_EQ(hash_hex(1), "0000000000000001");
  EXPECT_EQ(parse_hash_hex("66677e8ea897a0d4", "x"), 0x66677e8ea897a0d4ULL);
  EXPECT_THROW(parse_hash_hex("66677E8EA897A0D4", "x"), std::invalid_argument);
  EXPECT_THROW(parse_hash_hex("6667", "x"), std::invalid_argument);
}

TEST(Text, ShortenedCutsLongTextOnly) {
  EXPECT_EQ(shortened("short"), "short");
  EXPECT_EQ(shortened(std::string(100, 'a'), 10), "aaaaaaa...");
  EXPECT_EQ(shortened(std::string(100, 'a')).size(), 60U);
}

TEST(Text, ShortenedNeverCutsInsideAUtf8Character) {
  // "ä" is two bytes: a cut after 7 bytes would split the fourth one
  EXPECT_EQ(shortened("\u00e4\u00e4\u00e4\u00e4\u00e4\u00e4", 10), "\u00e4\u00e4\u00e4...");
}

TEST(Text, TerminalTextEscapesControlCharactersAndBytesThatAreNotUtf8) {
  EXPECT_EQ(terminal_text("evil\n\x1b[31mred\tx\r"), "evil\\n\\x1b[31mred\\tx\\r");
  EXPECT_EQ(terminal_text("\xff\xfe ok"), "\\xff\\xfe ok");
  EXPECT_EQ(terminal_text("del\x7f c1\u0085"), "del\\x7f c1\\x85");
  EXPECT_EQ(terminal_text("\u00dcn\u00efc\u00f6d\u00e9 \u65e5\u672c"), "\u00dcn\u00efc\u00f6d\u00e9 \u65e5\u672c");
  EXPECT_TRUE(is_plain_text("\u00dcn\u00efc\u00f6d\u00e9 \u65e5\u672c a\\b"));
  EXPECT_FALSE(is_plain_text("a\nb"));
  EXPECT_FALSE(is_plain_text("\xc3"));  // a character cut off
}

TEST(Text, DisplayWidthCountsColumnsNotBytes) {
  EXPECT_EQ(display_width("abc"), 3U);
  EXPECT_EQ(display_width("\u00e4\u00f6\u00fc"), 3U);    // 6 bytes
  EXPECT_EQ(display_width("\u65e5\u672c\u8a9e"), 6U);    // wide: 9 bytes, 6 columns
  EXPECT_EQ(display_width("e\u0301"), 1U);                 // a combining accent takes none
  EXPECT_EQ(display_width(terminal_text("a\tb")), 4U);     // "a\tb" as shown
}

}  // namespace
}  // namespace teamtune::base
