// zlib's own decompressor, to read back what the server gzipped.
#pragma once

#include <gtest/gtest.h>
#include <zlib.h>

#include <string>

namespace teamtune::serve::testing {

// one gzip member, decoded; fails the test unless it is exactly one whole member (its CRC
// and size checked, nothing after it)
inline std::string gunzip(const std::string& member) {
  z_stream stream{};
  EXPECT_EQ(inflateInit2(&stream, 15 + 16), Z_OK);  // +16: a gzip wrapper
  std::string out;
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(member.data()));
  stream.avail_in = static_cast<uInt>(member.size());
  int result = Z_OK;
  char buffer[16384];
  while (result == Z_OK) {
    stream.next_out = reinterpret_cast<Bytef*>(buffer);
    stream.avail_out = sizeof buffer;
    result = inflate(&stream, Z_NO_FLUSH);
    out.append(buffer, sizeof buffer - stream.avail_out);
  }
  EXPECT_EQ(result, Z_STREAM_END);
  EXPECT_EQ(stream.avail_in, 0U) << "bytes after the member";
  inflateEnd(&stream);
  return out;
}

}  // namespace teamtune::serve::testing
