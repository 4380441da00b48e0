#pragma once
// The rotation transform (Tr-01) and the rotated kinematics (mb-02).
//
//     [x̃_i]   [ cos θ_i   sin θ_i ] [x_i]
//     [ỹ_i] = [−sin θ_i   cos θ_i ] [y_i] ,        i = 0, 1, …, N
//
// i.e. the position expressed in the robot's own body frame. Along (mb-01):
//
//     θ̇_i = ω_i,   d x̃_i/dt = v_i + ω_i ỹ_i,   d ỹ_i/dt = −ω_i x̃_i .        (mb-02)

#include "cotrack/model/pose.hpp"

namespace cotrack {

/// (x̃, ỹ): the position of a pose rotated into its own heading frame.
struct RotatedPosition {
  double x_tilde = 0.0;
  double y_tilde = 0.0;
};

/// (Tr-01).
RotatedPosition rotate_into_heading(const Pose& pose);

/// (mb-02): d/dt (x̃, ỹ) given the rotated position and the inputs.
RotatedPosition rotated_derivative(const RotatedPosition& r, const Velocity& u);

}  // namespace cotrack
