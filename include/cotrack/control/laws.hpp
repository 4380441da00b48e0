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
// The functions are inline: the fleet engine calls them once per robot and sample from
// its inner loop, and this is the only place the formulas are written.

#include "cotrack/control/local_view.hpp"

namespace cotrack {

/// Which of the three laws a fleet runs.
enum class Law { continuous, sampled, naive_hold };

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

}  // namespace cotrack
