#include "simcore/random.h"

#include <boost/random/normal_distribution.hpp>

namespace teamtune::simcore {

double Random::normal() { return boost::random::normal_distribution<double>()(engine_); }

}  // namespace teamtune::simcore
