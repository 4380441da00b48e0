#include "cotrack/analysis/quantile.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace cotrack {

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  // NaN last: a total order, so the sort is defined on a sample with NaN in it.
  std::sort(v.begin(), v.end(), [](double a, double b) { return std::isnan(b) ? !std::isnan(a) : a < b; });
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double f = pos - static_cast<double>(lo), a = v[lo], b = v[hi];
  // On an order statistic, or between equal ones, the value itself (0·∞ and ∞ − ∞ are NaN).
  if (f == 0 || a == b) return a;
  // Between an infinity and a number, that infinity; between −∞ and +∞ nothing.
  if (std::isinf(a) || std::isinf(b)) return std::isinf(a) && std::isinf(b) ? std::nan("") : std::isinf(a) ? a : b;
  return a + f * (b - a);
}

}  // namespace cotrack
