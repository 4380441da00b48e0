#pragma once
// Errors in units in the last place, against a long double reference.

#include <cmath>

namespace cotrack::testing {

/// |a − b| in units of the last place of b (rounded to double).
inline double ulps(double a, long double b) {
  const double ref = static_cast<double>(b);
  const double ulp = std::nextafter(std::fabs(ref), INFINITY) - std::fabs(ref);
  return static_cast<double>(std::fabs(static_cast<long double>(a) - b)) / ulp;
}

}  // namespace cotrack::testing
