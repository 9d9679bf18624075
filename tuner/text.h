// Numbers in the tuner's messages.
#pragma once

#include <string>

namespace teamtune::tuner {

// The shortest text that reads back as the same double ("0.8", not 0.80000000000000004),
// so a message names exactly the value given and two different values never look alike.
std::string exact_text(double value);

}  // namespace teamtune::tuner
