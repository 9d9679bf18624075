// A worker's response line as the coordinator reads it (execution/worker.h): a worker that
// misbehaves must fail its attempt, never the coordinator. read_answer turns every
// problem into a failed attempt rather than an exception, so here nothing may escape.
#include <string>

#include "tests/fuzz/fuzz.h"
#include "execution/worker.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return teamtune::fuzz::parse_or_refuse(data, size, [](std::string_view text) {
    teamtune::execution::read_answer(std::string(text), 1);
  });
}
