#pragma once
// The robots' clocks of a scenario whose `clocks.phase` or `clocks.drift_ppm` is a range
// (docs/scenario-format.md, "clocks"): each robot's phase and drift drawn from the seed.
//
// Robot i's draws come from SplitMix64(derive_seed(derive_seed(seed, kClockDrawStream), i)):
// its first uniform() u₁ gives the phase a + (b − a)·u₁, its second u₂ the drift. Both are
// drawn whether or not they are used, so changing one range (or making it a constant) never
// changes the other's draws, and robot i's clock does not depend on N. The scenario reader
// calls this when it builds the scenario (io/scenario_sections.cpp); per-robot entries of
// clocks.robots then replace what they name.

#include <cstdint>
#include <vector>

#include "cotrack/sim/imperfections.hpp"

namespace cotrack {

/// The stream of the clock draws from the seed. Other draws from the seed must use other
/// streams. The value spells "clock" in ASCII.
inline constexpr std::uint64_t kClockDrawStream = 0x636C6F636BULL;

/// Robots 1..n's clocks (robot i at index i - 1): the phase and the drift each constant when
/// their range is (lo == hi), else drawn in [lo, hi] as above; every robot's jitter is `jitter_s`.
std::vector<RobotClock> draw_robot_clocks(int n, const UniformRange& phase_s, const UniformRange& drift_ppm,
                                          double jitter_s, std::uint64_t seed);

}  // namespace cotrack
