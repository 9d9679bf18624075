#include "tuner/text.h"

#include <charconv>

namespace teamtune::tuner {

std::string exact_text(double value) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

}  // namespace teamtune::tuner
