#pragma once
// The leader's own path (re-01), alone: ẋ0 = v0 cos θ0, ẏ0 = v0 sin θ0, θ̇0 = ω0,
// integrated by the dense-output Dormand–Prince stepper and sampled on a uniform grid.
// Used to measure Assumption 1 (the bound M on |x0|, |y0|) without simulating a fleet.

#include <vector>

#include "cotrack/leader/reference.hpp"
#include "cotrack/model/pose.hpp"

namespace cotrack {

struct LeaderPathOptions {
  double step_s = 0.01;          ///< sampling grid of the returned poses
  double abs_tolerance = 1e-12;
  double rel_tolerance = 1e-12;
};

/// Leader poses at t = k·step_s, k = 0 … ⌊horizon/step⌋, plus t = horizon if not on the grid.
std::vector<Pose> leader_path(const LeaderReference& leader, double horizon_s,
                              const LeaderPathOptions& options = {});

/// A pose at t_from moved to t_to as a unicycle driven by the leader's v0, ω0 — where a node
/// that followed the leader's motion since t_from is at t_to (the delay compensation of
/// control/robot_controller.hpp). Error-controlled Dormand–Prince at the options' tolerances.
Pose advance_along_leader(const LeaderReference& leader, const Pose& pose, double t_from_s, double t_to_s,
                          const LeaderPathOptions& options = {});

/// The same motion in closed form, from the leader's own poses at t_from and t_to: a unicycle
/// driven by (v0, ω0) keeps the angle δ = θ − θ_0(t_from) between its heading and the leader's,
/// so its velocity is the leader's rotated by δ and
///
///     (x, y)(t_to) = (x, y) + R(δ) (p_0(t_to) − p_0(t_from)),   θ(t_to) = θ + θ_0(t_to) − θ_0(t_from).   (T3)
///
/// Exact given the two leader poses; O(1). The trigger's `leader` predictor uses it at sample
/// instants, where the simulator has the leader's poses.
Pose advance_with_leader_poses(const Pose& pose, const Pose& leader_from, const Pose& leader_to);

}  // namespace cotrack
