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

}  // namespace
}  // namespace teamtune::base
