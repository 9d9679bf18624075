// Small summaries of samples that several layers report.
#pragma once

#include <vector>

namespace teamtune::base {

// The median (the mean of the middle two for an even count); 0 for no values, which
// summaries print as "none happened" rather than carry a NaN into JSON.
double median(std::vector<double> values);

}  // namespace teamtune::base
