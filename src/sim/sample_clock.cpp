#include "cotrack/sim/sample_clock.hpp"

#include <algorithm>

#include "cotrack/sim/channel.hpp"
#include "cotrack/sim/sampling_grid.hpp"

namespace cotrack {

double sample_instant(const RobotClock& clock, double period_s, std::int64_t k, std::uint64_t seed,
                      int robot) noexcept {
  const double nominal = sample_time(static_cast<std::size_t>(k), period_s);
  if (clock.ideal()) return nominal;
  double t = clock.phase_s + nominal * (1.0 + clock.drift_ppm * 1e-6);
  if (clock.jitter_s > 0)
    t += clock.jitter_s * channel_normal(seed, DrawStream::clock, static_cast<std::uint64_t>(robot), 0, k, 0);
  return std::max(0.0, t);
}

}  // namespace cotrack
