#pragma once
// The rotation transform (Tr-01) and the rotated kinematics (mb-02).
//
//     [x̃_i]   [ cos θ_i   sin θ_i ] [x_i]
//     [ỹ_i] = [−sin θ_i   cos θ_i ] [y_i] ,        i = 0, 1, …, N
//
// i.e. the position expressed in the robot's own body frame. Along (mb-01):
//
//     θ̇_i = ω_i,   d x̃_i/dt = v_i + ω_i ỹ_i,   d ỹ_i/dt = −ω_i x̃_i .        (mb-02)

#include <cmath>

#include "cotrack/model/pose.hpp"

namespace cotrack {

/// (x̃, ỹ): the position of a pose rotated into its own heading frame.
struct RotatedPosition {
  double x_tilde = 0.0;
  double y_tilde = 0.0;
};

/// (Tr-01) with cos θ and sin θ already at hand (the fleet engine computes them once per
/// robot and interval and uses them twice). Inline: it sits in the inner loop of the engine.
inline RotatedPosition rotate_into_heading(const Pose& pose, double cos_theta, double sin_theta) noexcept {
  return {cos_theta * pose.x + sin_theta * pose.y, -sin_theta * pose.x + cos_theta * pose.y};
}

/// (Tr-01).
inline RotatedPosition rotate_into_heading(const Pose& pose) noexcept {
  return rotate_into_heading(pose, std::cos(pose.theta), std::sin(pose.theta));
}

/// (mb-02): d/dt (x̃, ỹ) given the rotated position and the inputs.
RotatedPosition rotated_derivative(const RotatedPosition& r, const Velocity& u);

}  // namespace cotrack
