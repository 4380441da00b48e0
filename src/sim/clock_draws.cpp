// The robots' clocks drawn from the seed (sim/clock_draws.hpp).

#include "cotrack/sim/clock_draws.hpp"

#include "cotrack/random/splitmix.hpp"  // SplitMix64, derive_seed

namespace cotrack {

std::vector<RobotClock> draw_robot_clocks(int n, const UniformRange& phase_s, const UniformRange& drift_ppm,
                                          double jitter_s, std::uint64_t seed) {
  const std::uint64_t stream = derive_seed(seed, kClockDrawStream);
  std::vector<RobotClock> clocks(static_cast<std::size_t>(n));
  for (int i = 1; i <= n; ++i) {
    SplitMix64 rng(derive_seed(stream, static_cast<std::uint64_t>(i)));
    const double u_phase = rng.uniform();
    const double u_drift = rng.uniform();
    RobotClock& c = clocks[static_cast<std::size_t>(i - 1)];
    c.phase_s = phase_s.constant() ? phase_s.lo : phase_s.lo + (phase_s.hi - phase_s.lo) * u_phase;
    c.drift_ppm = drift_ppm.constant() ? drift_ppm.lo : drift_ppm.lo + (drift_ppm.hi - drift_ppm.lo) * u_drift;
    c.jitter_s = jitter_s;
  }
  return clocks;
}

}  // namespace cotrack
