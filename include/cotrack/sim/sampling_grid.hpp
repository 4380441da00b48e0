#pragma once
// The sampling grid of the sampled-data laws (cont-000) on [0, t_final]: instants
// t_k = k·T0 for k = 0..K−1 and the end t_K = t_final, so the last interval
// [t_{K−1}, t_final] may be shorter than T0.
//
// t_k is computed as k * period, never by accumulating t += period (docs/design.md): the
// products are exact up to one rounding, a sum would drift by k roundings. Every engine that
// samples (the core simulator, the fleet engine's leader) counts its intervals here, so they
// agree on K and on every t_k bit for bit. The output schedule at the samples
// (sim/output_schedule.hpp) is this grid.

#include <cstddef>

namespace cotrack {

/// K, the number of sampling intervals: the smallest K ≥ 1 with K·T0 ≥ t_final, the
/// products computed as sample_time does. Throws std::invalid_argument unless both are
/// positive and finite.
std::size_t count_intervals(double period, double t_final);

/// t_k = k·T0, as k * period.
inline double sample_time(std::size_t k, double period) noexcept { return static_cast<double>(k) * period; }

/// Instant k of the grid of K = `intervals` intervals: t_k = k·T0 for k < K, the end
/// t_K = t_final for k ≥ K (the one place that says the last sample is t_final).
inline double grid_time(std::size_t k, std::size_t intervals, double period, double t_final) noexcept {
  return k < intervals ? sample_time(k, period) : t_final;
}

}  // namespace cotrack
