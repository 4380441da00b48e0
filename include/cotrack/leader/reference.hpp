#pragma once
// The leader (re-01): a unicycle driven by known time functions v0(t), ω0(t),
//
//     ẋ_0 = v_0(t) cos θ_0,   ẏ_0 = v_0(t) sin θ_0,   θ̇_0 = ω_0(t),
//
// broadcast to every follower (the paper assumes all robots know v0 and ω0).
// Assumptions 1–2 (boundedness of x_0, y_0; bounds and persistent excitation of ω0)
// are properties of these functions; cotrack measures them in the analysis layer.

#include "cotrack/leader/expression.hpp"
#include "cotrack/model/pose.hpp"

namespace cotrack {

class LeaderReference {
 public:
  LeaderReference(Pose initial_pose, Expression v0, Expression omega0)
      : initial_pose_(initial_pose), v0_(std::move(v0)), omega0_(std::move(omega0)) {}

  const Pose& initial_pose() const noexcept { return initial_pose_; }
  double v0(double t) const { return v0_(t); }
  double omega0(double t) const { return omega0_(t); }
  /// dω0/dt, numerically (used by the analysis of Assumption 2 only).
  double omega0_dot(double t) const { return omega0_.derivative(t); }
  Velocity input(double t) const { return {v0(t), omega0(t)}; }

  const Expression& v0_expression() const noexcept { return v0_; }
  const Expression& omega0_expression() const noexcept { return omega0_; }

 private:
  Pose initial_pose_;
  Expression v0_;
  Expression omega0_;
};

}  // namespace cotrack
