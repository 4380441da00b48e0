#pragma once
// What one robot knows when it computes its command: the distributed contract.
//
// The virtual errors of Section II need, of every node j that robot i hears, only two
// numbers: its offset-shifted heading θ_j and its offset-shifted position rotated into that
// heading (Tr-01),
//
//     x̃_j = cos θ_j · x_j + sin θ_j · y_j        (x_j, y_j shifted by p_j0, Remark 1).
//
// So that pair is what a robot broadcasts (RobotBroadcast). The sender computes x̃_j once,
// however many robots hear it; on a network a message is two doubles. Robot i sees its own
// pair, the pairs its in-neighbours sent with the weights a_ij (j = 0 is the leader, whose
// pose is unshifted), the leader's broadcast (t, v0(t), ω0(t)) and its own gains. It never
// sees the fleet, so a simulator and a network runtime call the very same law.

#include <span>

#include "cotrack/model/pose.hpp"
#include "cotrack/model/rotation.hpp"

namespace cotrack {

/// What node j shares at a sample: θ_j and x̃_j of its (offset-shifted) pose.
struct RobotBroadcast {
  double theta = 0.0;
  double x_tilde = 0.0;
};

/// The broadcast of a pose: (θ, x̃) with x̃ by (Tr-01).
inline RobotBroadcast broadcast_of(const Pose& shifted_pose) noexcept {
  return {shifted_pose.theta, rotate_into_heading(shifted_pose).x_tilde};
}

/// Same, with cos θ and sin θ of the pose already computed by the caller.
inline RobotBroadcast broadcast_of(const Pose& shifted_pose, double cos_theta, double sin_theta) noexcept {
  return {shifted_pose.theta, rotate_into_heading(shifted_pose, cos_theta, sin_theta).x_tilde};
}

/// A broadcast received from in-neighbour j with weight a_ij.
struct ReceivedBroadcast {
  double weight = 0.0;   ///< a_ij > 0
  RobotBroadcast from;   ///< what j sent (the leader's own pose for j = 0)
};

/// The leader's broadcast: time and its reference velocities at that time.
struct LeaderBroadcast {
  double t = 0.0;
  double v0 = 0.0;
  double omega0 = 0.0;
};

/// Positive gains k_v, k_ω of (cont-00) / (cont-000).
struct Gains {
  double kv = 1.0;
  double komega = 0.5;
};

struct LocalView {
  RobotBroadcast self;                            ///< robot i's own θ_i, x̃_i
  std::span<const ReceivedBroadcast> neighbours;  ///< from its in-neighbours, with a_ij
  LeaderBroadcast leader;
  Gains gains;
};

}  // namespace cotrack
