#include "serve/encoding.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <stdexcept>

namespace teamtune::serve {

namespace {

std::string lowercase_trimmed(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return "";
  text = text.substr(first, text.find_last_not_of(" \t") - first + 1);
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower;
}

// q of one coding's parameters (";q=0.5"); 1 when absent or unreadable
double quality(std::string_view parameters) {
  std::size_t start = 0;
  while (start < parameters.size()) {
    const std::size_t end = std::min(parameters.find(';', start), parameters.size());
    const std::string parameter = lowercase_trimmed(parameters.substr(start, end - start));
    if (parameter.rfind("q=", 0) == 0) {
      double q = 1;
      const auto [ptr, error] = std::from_chars(parameter.data() + 2, parameter.data() + parameter.size(), q);
      return error == std::errc() && ptr == parameter.data() + parameter.size() ? q : 1;
    }
    start = end + 1;
  }
  return 1;
}

void append_little_endian(std::string& out, unsigned long value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

// the 10-byte member header: deflate, no name or time, any OS (RFC 1952, 2.3)
constexpr char kHeader[] = {'\x1f', '\x8b', '\x08', 0, 0, 0, 0, 0, 0, '\xff'};
// an empty final block (fixed Huffman codes, the end-of-block code alone): what ends a
// stream of fully flushed parts
constexpr char kFinalBlock[] = {'\x03', '\x00'};

}  // namespace

bool accepts_gzip(std::string_view accept_encoding) {
  std::size_t start = 0;
  while (start <= accept_encoding.size()) {
    const std::size_t end = std::min(accept_encoding.find(',', start), accept_encoding.size());
    const std::string_view item = accept_encoding.substr(start, end - start);
    const std::size_t semicolon = std::min(item.find(';'), item.size());
    const std::string coding = lowercase_trimmed(item.substr(0, semicolon));
    if ((coding == "gzip" || coding == "x-gzip" || coding == "*") && quality(item.substr(semicolon)) > 0) return true;
    start = end + 1;
  }
  return false;
}

DeflatedPart deflate_part(std::string_view text) {
  if (text.size() > 0x7fffffffU) throw std::length_error("gzip: a text of more than 2 GiB");
  z_stream stream{};
  // windowBits -15: raw deflate, no zlib or gzip wrapper; memLevel 8 is zlib's default
  if (deflateInit2(&stream, Z_DEFAULT_COMPRESSION, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    throw std::runtime_error("zlib: deflateInit2 failed");
  }
  DeflatedPart part;
  // deflateBound is for a finished stream; a full flush adds at most an empty stored block
  part.deflated.resize(deflateBound(&stream, static_cast<uLong>(text.size())) + 16);
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  stream.avail_in = static_cast<uInt>(text.size());
  stream.next_out = reinterpret_cast<Bytef*>(part.deflated.data());
  stream.avail_out = static_cast<uInt>(part.deflated.size());
  const int result = deflate(&stream, Z_FULL_FLUSH);
  const bool done = result == Z_OK && stream.avail_in == 0 && stream.avail_out > 0;
  part.deflated.resize(part.deflated.size() - stream.avail_out);
  deflateEnd(&stream);
  if (!done) throw std::runtime_error("zlib: deflate did not take the whole text");
  part.crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size()));
  part.size = text.size();
  return part;
}

std::string gzip_joined(std::initializer_list<const DeflatedPart*> parts) {
  std::size_t bytes = sizeof kHeader + sizeof kFinalBlock + 8;
  for (const DeflatedPart* part : parts) bytes += part->deflated.size();
  std::string out;
  out.reserve(bytes);
  out.append(kHeader, sizeof kHeader);
  unsigned long crc = crc32(0L, Z_NULL, 0);
  std::size_t size = 0;
  for (const DeflatedPart* part : parts) {
    out += part->deflated;
    crc = crc32_combine(crc, part->crc, static_cast<z_off_t>(part->size));
    size += part->size;
  }
  out.append(kFinalBlock, sizeof kFinalBlock);
  append_little_endian(out, crc);
  append_little_endian(out, static_cast<unsigned long>(size & 0xffffffffUL));
  return out;
}

std::string gzip(std::string_view text) {
  const DeflatedPart part = deflate_part(text);
  return gzip_joined({&part});
}

}  // namespace teamtune::serve
