#pragma once
// When a robot samples, on its own clock (sim/imperfections.hpp, `clocks`):
//
//     t_k^i = φ_i + k·T0·(1 + ρ_i·10⁻⁶) + σ_i·n_k^i,     n_k^i standard normal per instant,
//
// never before t = 0. An ideal clock gives t_k = k·T0 exactly, computed as k*period (never
// accumulated), as the paper's synchronous loop does. The leader's clock is always ideal.

#include <cstdint>

#include "cotrack/sim/imperfections.hpp"

namespace cotrack {

double sample_instant(const RobotClock& clock, double period_s, std::int64_t k, std::uint64_t seed,
                      int robot) noexcept;

}  // namespace cotrack
