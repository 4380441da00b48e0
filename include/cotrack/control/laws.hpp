#pragma once
// The per-robot control laws of Section III, as pure functions of a LocalView.
//
// Virtual errors of robot i (Section II, after Lemma 2), over its in-neighbours j
// (j = 0 the leader, weight a_i0):
//
//     e_θi = Σ_j a_ij (θ_i − θ_j),       e_x̃i = Σ_j a_ij (x̃_i − x̃_j),
//
// with x̃_j = cos θ_j x_j + sin θ_j y_j of (Tr-01), as node j broadcast it (local_view.hpp).
//
// Continuous law (cont-00):
//     ω_i = −k_ω e_θi(t) + ω_0(t),     v_i = −k_v e_x̃i(t) + v_0(t).
//
// Sampled-data law (cont-000): the consensus feedback is latched at t_k = k·T0, the
// leader's velocities stay exact between samples:
//     ω_i(t) = −k_ω e_θi(t_k) + ω_0(t),   v_i(t) = −k_v e_x̃i(t_k) + v_0(t),  t ∈ [t_k, t_{k+1}).
//
// Naive sample-and-hold (the Remark after Theorem 3 warns against it): v0 and ω0 are
// held at t_k too, so the loop cannot cancel a time-varying reference and ripples:
//     ω_i(t) = −k_ω e_θi(t_k) + ω_0(t_k),  v_i(t) = −k_v e_x̃i(t_k) + v_0(t_k).
//
// Kanayama's tracking law (Kanayama, Kimura, Miyazaki, Noguchi, "A stable tracking control
// method for an autonomous mobile robot", ICRA 1990), the rival the paper's law is compared
// with (docs/compare.md). It is not distributed: robot i is given its own reference directly.
//
// The reference of robot i. The paper's offsets (Remark 1) are constant in the world frame:
// robot i should hold (x_0 + p^x_i0, y_0 + p^y_i0) with heading θ_0. That point moves with
// ẋ_r = ẋ_0 = v_0 cos θ_0, ẏ_r = v_0 sin θ_0, θ̇_r = ω_0, so it is a unicycle with
//
//     q_r = (x_0 + p^x_i0, y_0 + p^y_i0, θ_0),   v_r = v_0(t),   ω_r = ω_0(t).      (K0)
//
// In the offset-shifted frame (x − p^x_i0, y − p^y_i0, θ) the robot sees, the reference is the
// leader's own pose: q_r − q_i = q_0 − q'_i, so the errors need only the leader's pose and the
// robot's shifted pose. The errors, reference minus robot in the robot's frame:
//
//     e_x =  cos θ_i (x_0 − x'_i) + sin θ_i (y_0 − y'_i)
//     e_y = −sin θ_i (x_0 − x'_i) + cos θ_i (y_0 − y'_i)                               (K1)
//     e_θ =  θ_0 − θ_i
//
// and the law
//
//     v_i = v_r cos e_θ + K_x e_x,    ω_i = ω_r + v_r (K_y e_y + K_θ sin e_θ).          (K2)
//
// Under (K2) the errors obey ė_x = ω_i e_y − K_x e_x, ė_y = −ω_i e_x + v_r sin e_θ,
// ė_θ = −v_r (K_y e_y + K_θ sin e_θ). Linearised at 0 on a straight reference (ω_r = 0,
// v_r constant):
//
//     ė_x = −K_x e_x,    ė_y = v_r e_θ,    ė_θ = −v_r K_y e_y − v_r K_θ e_θ,            (K3)
//
// so e_x decays at K_x and (e_y, e_θ) has the characteristic polynomial s² + v_r K_θ s + v_r² K_y,
// critically damped when K_θ = 2 √K_y (tests/sim/kanayama_test.cpp checks the closed form).
// The law depends on e_θ only through sin and cos: it tracks θ_0 modulo 2π.
//
// Sampled like (cont-000) (`controller.period` given): the errors (K1) are latched at t_k, the
// reference velocities stay exact between samples:
//
//     v_i(t) = v_0(t) cos e_θ(t_k) + K_x e_x(t_k),
//     ω_i(t) = ω_0(t) + v_0(t) (K_y e_y(t_k) + K_θ sin e_θ(t_k)),    t ∈ [t_k, t_{k+1}).  (K4)
//
// The functions are inline: the fleet engine calls them once per robot and sample from
// its inner loop, and this is the only place the formulas are written.

#include <cmath>

#include "cotrack/control/local_view.hpp"

namespace cotrack {

/// Which law a fleet runs: the paper's three, and Kanayama's (K2), continuous or sampled (K4).
enum class Law { continuous, sampled, naive_hold, kanayama, kanayama_sampled };

/// Whether `law` is one of Kanayama's: each robot tracks its reference (K0), given directly.
constexpr bool is_kanayama(Law law) noexcept { return law == Law::kanayama || law == Law::kanayama_sampled; }

/// The consensus part of the command: (−k_v e_x̃i, −k_ω e_θi), evaluated on `view`.
struct ConsensusFeedback {
  double dv = 0.0;
  double domega = 0.0;
};

/// (e_x̃i, e_θi) of robot i.
struct VirtualErrors {
  double e_x_tilde = 0.0;
  double e_theta = 0.0;
};

inline VirtualErrors virtual_errors(const LocalView& view) noexcept {
  VirtualErrors e;
  for (const ReceivedBroadcast& n : view.neighbours) {
    e.e_theta += n.weight * (view.self.theta - n.from.theta);
    e.e_x_tilde += n.weight * (view.self.x_tilde - n.from.x_tilde);
  }
  return e;
}

inline ConsensusFeedback consensus_feedback(const LocalView& view) noexcept {
  const VirtualErrors e = virtual_errors(view);
  return {-view.gains.kv * e.e_x_tilde, -view.gains.komega * e.e_theta};
}

/// (cont-00).
inline Velocity continuous_law(const LocalView& view) noexcept {
  const ConsensusFeedback f = consensus_feedback(view);
  return {f.dv + view.leader.v0, f.domega + view.leader.omega0};
}

/// (cont-000): the feedback latched at the last sample plus the exact leader velocities now.
inline Velocity sampled_law(const ConsensusFeedback& latched, const LeaderBroadcast& now) noexcept {
  return {latched.dv + now.v0, latched.domega + now.omega0};
}

/// The naive hold: the feedback and the leader velocities, all as they were at t_k.
inline Velocity naive_hold_law(const ConsensusFeedback& latched, const LeaderBroadcast& at_sample) noexcept {
  return {latched.dv + at_sample.v0, latched.domega + at_sample.omega0};
}

/// Gains of (K2). Defaults: Kanayama et al. 1990's, K_x = 10 /s, K_y = 6.4e-3 /cm² = 64 /m²,
/// K_θ = 0.16 /cm = 16 /m (critically damped, K_θ = 2 √K_y).
struct KanayamaGains {
  double kx = 10.0;      ///< 1/s
  double ky = 64.0;      ///< 1/m²
  double ktheta = 16.0;  ///< 1/m
};

/// (K1): the reference minus the robot, in the robot's frame.
struct TrackingErrors {
  double ex = 0.0;
  double ey = 0.0;
  double etheta = 0.0;
};

/// (K1) of a robot's shifted pose against the leader's pose (its reference, (K0)).
inline TrackingErrors tracking_errors(const Pose& leader, const Pose& shifted_robot) noexcept {
  const double c = std::cos(shifted_robot.theta), s = std::sin(shifted_robot.theta);
  const double dx = leader.x - shifted_robot.x, dy = leader.y - shifted_robot.y;
  return {c * dx + s * dy, -s * dx + c * dy, leader.theta - shifted_robot.theta};
}

/// What (K4) latches: (K2) = (v_r · cos_etheta + kx_ex, ω_r + v_r · turn).
struct KanayamaFeedback {
  double cos_etheta = 1.0;  ///< cos e_θ
  double kx_ex = 0.0;       ///< K_x e_x
  double turn = 0.0;        ///< K_y e_y + K_θ sin e_θ
};

inline KanayamaFeedback kanayama_feedback(const TrackingErrors& e, const KanayamaGains& g) noexcept {
  return {std::cos(e.etheta), g.kx * e.ex, g.ky * e.ey + g.ktheta * std::sin(e.etheta)};
}

/// (K2) / (K4): the feedback (latched at t_k, or now) with the reference velocities now.
inline Velocity kanayama_law(const KanayamaFeedback& f, const LeaderBroadcast& now) noexcept {
  return {now.v0 * f.cos_etheta + f.kx_ex, now.omega0 + now.v0 * f.turn};
}

}  // namespace cotrack
