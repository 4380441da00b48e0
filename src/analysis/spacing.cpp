#include "cotrack/analysis/spacing.hpp"

#include <cmath>
#include <stdexcept>

namespace cotrack::analysis {

std::vector<double> log_spaced(double a, double b, int n) {
  if (!(a > 0) || !(b > 0) || n < 1) throw std::invalid_argument("log_spaced: need a, b > 0, n >= 1");
  if (n == 1) return {a};
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n - 1; ++k) out.push_back(a * std::pow(b / a, static_cast<double>(k) / (n - 1)));
  out.push_back(b);
  return out;
}

}  // namespace cotrack::analysis
