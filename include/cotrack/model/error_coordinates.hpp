#pragma once
// Error coordinates of a follower relative to the leader, (error-sys) and Lemma 2.
//
// With (x̃_i, ỹ_i) from (Tr-01) of the *offset-shifted* follower pose (Remark 1) and
// (x̃_0, ỹ_0) of the leader:
//
//     θ̄_i = θ_i − θ_0,   x̄_i = x̃_i − x̃_0,   ȳ_i = ỹ_i − ỹ_0 ,
//
// whose dynamics are (error-sys):
//
//     dθ̄_i/dt = ω_i − ω_0
//     dx̄_i/dt = (ω_i − ω_0) ỹ_i + ω_0 ȳ_i + v_i − v_0
//     dȳ_i/dt = −(ω_i − ω_0) x̃_i − ω_0 x̄_i .
//
// Lemma 2 maps them back to the world frame:
//
//     [x_i − x_0]          [x̄_i]          [cos θ_i − cos θ_0    sin θ_i − sin θ_0] [x_0]
//     [y_i − y_0] = R(θ_i) [ȳ_i] − R(θ_i) [−(sin θ_i − sin θ_0) cos θ_i − cos θ_0] [y_0]
//
// with R(θ) the rotation by +θ and θ_i = θ̄_i + θ_0, so (x̄, ȳ, θ̄) → 0 implies tracking.

#include <cmath>

#include "cotrack/model/pose.hpp"
#include "cotrack/model/rotation.hpp"

namespace cotrack {

/// (x̄_i, ȳ_i, θ̄_i) of (error-sys).
struct ErrorCoordinates {
  double xbar = 0.0;
  double ybar = 0.0;
  double thetabar = 0.0;
};

/// (error-sys) coordinates of an offset-shifted follower pose relative to the leader pose.
ErrorCoordinates error_coordinates(const Pose& shifted_follower, const Pose& leader);

/// Right-hand side of (error-sys).
ErrorCoordinates error_derivative(const Pose& shifted_follower, const Pose& leader,
                                  const Velocity& follower_input,
                                  const Velocity& leader_input);

/// Lemma 2: the world-frame difference (x_i − x_0, y_i − y_0) of the shifted follower,
/// reconstructed from its error coordinates and the leader pose.
struct PlanarVector {
  double x = 0.0;
  double y = 0.0;
};
PlanarVector world_difference_from_errors(const ErrorCoordinates& e, const Pose& leader);

/// The formation error of the outputs: (x_i − x_0 − p^x, y_i − y_0 − p^y, θ_i − θ_0),
/// i.e. the world-frame difference of the shifted follower pose from the leader pose.
struct FormationError {
  double ex = 0.0;
  double ey = 0.0;
  double etheta = 0.0;
};
inline FormationError formation_error(const Pose& shifted_follower, const Pose& leader) noexcept {
  return {shifted_follower.x - leader.x, shifted_follower.y - leader.y, shifted_follower.theta - leader.theta};
}
/// ‖(ex, ey, etheta)‖₂, radians counted with metres: robot i's term of E (docs/outputs.md).
inline double formation_error_norm(const FormationError& e) noexcept {
  return std::sqrt(e.ex * e.ex + e.ey * e.ey + e.etheta * e.etheta);
}

}  // namespace cotrack
