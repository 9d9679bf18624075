// A player that never answers, for the MPI tests: it joins the job as a teamtune rank
// does (the same build, so the same fingerprint) and takes its first match without ever
// answering, as a rank on a hung node would.
#include <chrono>
#include <thread>

#include "execution/mpi_executor.h"

int main() {
  const auto world = teamtune::execution::MpiWorld::join("--executor mpi");
  return world->serve([](const std::string&) -> std::string {
    for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
  });
}
