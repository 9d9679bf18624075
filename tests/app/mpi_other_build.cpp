// A rank of another build, for the MPI tests: it joins the job with a fingerprint no
// teamtune build has, as a node with another teamtune or another ODE would.
#include <iostream>
#include <stdexcept>

#include "execution/mpi_executor.h"

int main() {
  try {
    const auto world = teamtune::execution::MpiWorld::join("--executor mpi", "another build");
    std::cerr << "mpi_other_build: joined a job it must not play in\n";
    return 1;
  } catch (const std::invalid_argument&) {
    return 2;  // refused, as it must be: rank 0 says why
  }
}
