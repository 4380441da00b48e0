#pragma once
// Poses, unicycle kinematics and formation offsets.
//
// Unicycle kinematics (mb-01) of robot i (and of the leader, (re-01), with i = 0):
//
//     ẋ_i = v_i cos θ_i,   ẏ_i = v_i sin θ_i,   θ̇_i = ω_i .
//
// θ_i is a real number and is never wrapped: the paper's result holds on R, so a
// follower that starts 2π behind the leader turns a full circle to catch up.
//
// Formation offsets (Remark 1): robot i should hold (x_i, y_i) = (x_0, y_0) + p_i0.
// The shift x'_i = x_i − p^x_i0, y'_i = y_i − p^y_i0, θ'_i = θ_i turns that into plain
// tracking of the leader, and the shifted robot is again a unicycle (p_i0 is constant).

namespace cotrack {

/// Planar pose: position in metres, heading in radians (unwrapped).
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// Inputs of a unicycle: linear speed v (m/s) and angular speed ω (rad/s).
struct Velocity {
  double v = 0.0;
  double omega = 0.0;
};

/// Desired position of a follower relative to the leader, p_i0 = (p^x_i0, p^y_i0), metres.
struct Offset {
  double px = 0.0;
  double py = 0.0;
};

/// (mb-01) / (re-01): time derivative of a pose under the inputs u.
Pose unicycle_derivative(const Pose& pose, const Velocity& u);

/// Remark 1: the offset-shifted pose (x − p^x, y − p^y, θ) a robot shares with its neighbours.
Pose shift_by_offset(const Pose& pose, const Offset& offset);

/// Inverse of shift_by_offset.
Pose unshift_by_offset(const Pose& shifted, const Offset& offset);

}  // namespace cotrack
