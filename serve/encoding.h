// The server's own gzip (RFC 1952, on zlib). httplib, left to itself, compresses every
// response body again on every request — with Brotli at its highest quality when the
// client offers `br`, as browsers do: 1.9 s of CPU for a run page. teamtune serve instead
// compresses what it keeps once (a run's data, its page) and sends it as is.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

namespace teamtune::serve {

// Whether an Accept-Encoding value admits gzip: a `gzip` (or `x-gzip`, or `*`) coding
// whose q is not 0 (RFC 9110, 12.5.3).
bool accepts_gzip(std::string_view accept_encoding);

// `text` as one gzip member, at zlib's default level.
std::string gzip(std::string_view text);

// A part of a text compressed on its own: raw deflate from a fresh stream, ended by a full
// flush (byte-aligned, no final block), with its CRC-32 and length. Parts so made join
// into valid deflate in any order, since none refers back beyond its own start: a page
// whose parts change at different rates (its status line every request, its data every
// trial, its scripts never) is compressed part by part, each when it changes. Written
// here because zlib has no call for it (pigz does the same to compress in parallel).
struct DeflatedPart {
  std::string deflated;
  unsigned long crc = 0;
  std::size_t size = 0;
};
DeflatedPart deflate_part(std::string_view text);

// One gzip member of the parts' texts in this order.
std::string gzip_joined(std::initializer_list<const DeflatedPart*> parts);

}  // namespace teamtune::serve
