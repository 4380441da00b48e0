#pragma once
// The one divergence rule of every run, whoever computes it.
//
// A run has diverged at t when a state component is not finite, or when the fleet's max
// formation error
//
//     E(t) = max_i ‖(x_i − x_0 − p^x_i0, y_i − y_0 − p^y_i0, θ_i − θ_0)‖₂
//
// (docs/outputs.md; radians count with metres) exceeds the bound B, the scenario's
// `simulation.divergence_bound` (default 1e6). The run stops there: both engines (the
// general simulator at the integrator step, the fleet engine at the sample) ask this rule and
// nothing else, so `cotrack run`, `fleet`, `sweep`, `compare`, `analyze`'s empirical search,
// `launch`'s reference run and Python's Run all call a run diverged for the same reason.
//
// Why E and not the state: a formation that drifts off as a whole while keeping its shape
// has not diverged (the leader's own path may be far from the origin), and a loop that does
// diverge shows it in E long before a pose component reaches 1e6.

#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "cotrack/model/error_coordinates.hpp"
#include "cotrack/model/pose.hpp"

namespace cotrack {

/// `simulation.divergence_bound` when the scenario does not set it.
inline constexpr double kDefaultDivergenceBound = 1e6;

struct DivergenceRule {
  double bound = kDefaultDivergenceBound;

  /// Whether follower i (its offset-shifted pose) breaks the rule against the leader: a
  /// component of either pose is not finite, or ‖e_i‖ > bound.
  bool breaks(const Pose& shifted_follower, const Pose& leader) const noexcept {
    const double e = formation_error_norm(formation_error(shifted_follower, leader));
    return !std::isfinite(e) || e > bound;  // a non-finite component makes e non-finite
  }

  /// The first follower (index into `shifted_poses`, leader first) that breaks the rule, or
  /// nothing. A non-finite leader breaks it for every follower.
  std::optional<std::size_t> first_breaking(std::span<const Pose> shifted_poses) const noexcept {
    for (std::size_t i = 1; i < shifted_poses.size(); ++i)
      if (breaks(shifted_poses[i], shifted_poses[0])) return i;
    return std::nullopt;
  }

  /// One sentence for the reports: what broke the rule at t, from the poses then.
  std::string message(double t, std::span<const Pose> shifted_poses) const;
};

}  // namespace cotrack
