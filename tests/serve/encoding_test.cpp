// The server's own gzip (serve/encoding.h): what zlib's real decompressor reads back, and
// which Accept-Encoding values take it.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "serve/encoding.h"
#include "tests/serve/gunzip.h"

namespace teamtune::serve {
namespace {

using testing::gunzip;

// text like a page's: words repeated, with noise that compresses badly
std::string page_like(std::size_t size, unsigned seed) {
  std::mt19937 random(seed);
  const std::vector<std::string> words{"<td>", "trial", "0.4375", "</td>", "goals", "\n", "vega", "\x01"};
  std::string text;
  while (text.size() < size) {
    text += random() % 4 == 0 ? std::string(1, static_cast<char>(random() % 256)) : words[random() % words.size()];
  }
  text.resize(size);
  return text;
}

TEST(Gzip, PartsCompressedApartJoinIntoOneMemberOfTheWholeText) {
  const std::string head = page_like(300000, 1);
  const std::string tail = page_like(70000, 2);
  const DeflatedPart head_part = deflate_part(head);
  const DeflatedPart tail_part = deflate_part(tail);
  for (const std::string& middle : {std::string(), std::string("<p id=\"live\">running · 12 trials</p>\n"),
                                    page_like(100000, 3)}) {
    const DeflatedPart middle_part = deflate_part(middle);
    const std::string member = gzip_joined({&head_part, &middle_part, &tail_part});
    EXPECT_EQ(gunzip(member), head + middle + tail) << middle.size();
    EXPECT_LT(member.size(), (head.size() + middle.size() + tail.size()) * 3 / 4);
    // in another order, the other text
    EXPECT_EQ(gunzip(gzip_joined({&tail_part, &middle_part, &head_part})), tail + middle + head);
  }
  const DeflatedPart empty = deflate_part("");
  EXPECT_EQ(gunzip(gzip_joined({})), "");
  EXPECT_EQ(gunzip(gzip_joined({&empty, &empty})), "");
  EXPECT_EQ(gunzip(gzip_joined({&empty, &tail_part, &empty})), tail);
}

TEST(Gzip, OneTextIsOneMember) {
  for (const std::string& text : {std::string(), std::string("{}"), page_like(1 << 20, 4)}) {
    EXPECT_EQ(gunzip(gzip(text)), text);
  }
}

TEST(Gzip, TakenWhenTheClientOffersItWithAQualityAbove0) {
  for (const char* yes : {"gzip", "gzip, deflate", "gzip, deflate, br, zstd", "br;q=1.0, GZIP;q=0.5", " x-gzip ",
                          "*", "deflate, gzip;q=0.001", "gzip;level=1"}) {
    EXPECT_TRUE(accepts_gzip(yes)) << yes;
  }
  // odd but harmless: a q that is no number counts as 1
  for (const char* odd : {"gzip;", "gzip;q=", ",,gzip,,", "gzip ;q=x"}) EXPECT_TRUE(accepts_gzip(odd)) << odd;
  for (const char* no : {"", "identity", "br", "deflate, br", "gzip;q=0", "gzip; q=0.000", "*;q=0", "gzipx",
                         "ungzip", ",", ";", ";q=1", " , ; "}) {
    EXPECT_FALSE(accepts_gzip(no)) << no;
  }
}

}  // namespace
}  // namespace teamtune::serve
