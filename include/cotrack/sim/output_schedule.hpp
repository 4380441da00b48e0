#pragma once
// The times a run reports at: the one output schedule of every engine and of every reader of
// a run's outputs (sim/run.hpp, sim/closed_loop.hpp, analysis/drive_metrics.hpp,
// use/requests.hpp, `cotrack launch`).
//
// - The scenario's output times (simulation.output_period Δ_out): t_j = min(j·Δ_out, t_final),
//   j = 0 … ⌊t_final/Δ_out + 1e-9⌋. The 1e-9 (relative to Δ_out) keeps an output at t_final
//   when t_final/Δ_out rounds just below an integer; the clamp makes that last time t_final
//   itself, not the product j·Δ_out one rounding beside it.
// - At the samples (studies that measure at the sampling instants, RunOptions::
//   outputs_at_samples): the sampling grid t_k = k·T0 (k < K) and t_K = t_final
//   (sim/sampling_grid.hpp), K + 1 times.
// - Unclamped (`cotrack launch`, which records odometry up to --duration): t_j = j·Δ_out for
//   every j with j·Δ_out ≤ t_end + 1e-9 s, the products themselves (no clamp to t_end). Kept
//   as the launch has always written its times; it differs from the first only in how a time
//   within rounding of t_end is counted and written.
//
// Every time is computed as a product j·Δ (never accumulated), so every caller gets the same
// bits for the same j.

#include <cmath>
#include <cstddef>

#include "cotrack/sim/scenario.hpp"

namespace cotrack {

class OutputSchedule {
 public:
  /// t_j = min(j·Δ, t_end), j = 0 … ⌊t_end/Δ + 1e-9⌋. std::invalid_argument unless both are
  /// positive and finite.
  static OutputSchedule every(double output_period_s, double t_end_s);
  /// t_k = k·T0 for k < K and t_K = t_final (count_intervals: K). std::invalid_argument
  /// unless both are positive and finite.
  static OutputSchedule at_samples(double period_s, double t_final_s);
  /// t_j = j·Δ for every j with j·Δ ≤ t_end + 1e-9 s (no clamp). std::invalid_argument
  /// unless both are positive and finite.
  static OutputSchedule unclamped(double output_period_s, double t_end_s);
  /// every(Δ, t_end).size(), as a double: what a request's cost is estimated from before
  /// anything runs (use/requests.hpp), where an output period typed wrong (1e-15 s) must be
  /// refused with its count, not overflow a std::size_t.
  static double count(double output_period_s, double t_end_s) noexcept {
    return std::floor(t_end_s / output_period_s + 1e-9) + 1;
  }
  /// The scenario's schedule: at_samples(controller.period, t_final) if `outputs_at_samples`,
  /// else every(simulation.output_period, t_final).
  static OutputSchedule of(const Scenario& s, bool outputs_at_samples = false);

  /// The number of output times (at least 1: t_0 = 0).
  std::size_t size() const noexcept { return size_; }
  /// Output time j (j < size()).
  double time(std::size_t j) const noexcept;
  /// The last output time, time(size() − 1): the horizon of the run metrics.
  double last() const noexcept { return time(size_ - 1); }

 private:
  enum class Kind { every, at_samples, unclamped };
  OutputSchedule(Kind kind, double step_s, double end_s, std::size_t size) noexcept
      : kind_(kind), step_s_(step_s), end_s_(end_s), size_(size) {}

  Kind kind_;
  double step_s_;  // Δ_out, or T0 at the samples
  double end_s_;   // t_final (t_end)
  std::size_t size_;
};

}  // namespace cotrack
