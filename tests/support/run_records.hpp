#pragma once
// Runs of the run contract (sim/run.hpp) on a chosen engine, and how far two records of one
// schedule are apart — with the agreement the two engines can have.

#include <algorithm>
#include <cmath>

#include "cotrack/sim/run.hpp"

namespace cotrack::testing {

inline RunRecord run_with(const Scenario& s, Engine e) {
  RunOptions o;
  o.engine = e;
  return simulate_run(s, o);
}

/// The largest difference of any pose component (x, y, θ) between two records of one schedule.
inline double max_pose_difference(const RunRecord& a, const RunRecord& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.poses.size(); ++i)
    d = std::max({d, std::abs(a.poses[i].x - b.poses[i].x), std::abs(a.poses[i].y - b.poses[i].y),
                  std::abs(a.poses[i].theta - b.poses[i].theta)});
  return d;
}

inline double max_input_difference(const RunRecord& a, const RunRecord& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.inputs.size(); ++i)
    d = std::max({d, std::abs(a.inputs[i].v - b.inputs[i].v), std::abs(a.inputs[i].omega - b.inputs[i].omega)});
  return d;
}

/// The agreement the two engines can have on a run: the general simulator's error control
/// admits an error of abs + rel·|x| per step, at least one step per sampling interval, and
/// the fleet engine is at rounding level (docs/performance.md), so after K intervals the
/// two differ by at most about K·(abs + rel·max|x|) — if the errors added up, which on a
/// converging loop they do not.
inline double agreement_bound(const Scenario& s, const RunRecord& r) {
  double largest = 0;
  for (const Pose& p : r.poses) largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.theta)});
  const double intervals = std::ceil(s.simulation.t_final_s / s.controller.period_s);
  return intervals * (s.simulation.abs_tolerance + s.simulation.rel_tolerance * largest);
}

}  // namespace cotrack::testing
