#include "base/random.h"

#include <boost/random/normal_distribution.hpp>

namespace teamtune::base {

double Random::normal() { return boost::random::normal_distribution<double>()(engine_); }

}  // namespace teamtune::base
