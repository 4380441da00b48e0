#include "cotrack/sim/sampling_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cotrack {

std::size_t count_intervals(double period, double t_final) {
  if (!(period > 0) || !(t_final > 0) || !std::isfinite(period) || !std::isfinite(t_final))
    throw std::invalid_argument("count_intervals: period and t_final must be positive");
  // ceil(t_final / T0) can be one off either way once rounded; settle it on the products
  // sample_time computes, which are what the loops compare with t_final.
  auto k = static_cast<std::size_t>(std::ceil(t_final / period));
  while (k > 1 && sample_time(k - 1, period) >= t_final) --k;
  while (sample_time(k, period) < t_final) ++k;
  return std::max<std::size_t>(k, 1);
}

}  // namespace cotrack
