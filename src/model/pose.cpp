#include "cotrack/model/pose.hpp"

#include <cmath>

namespace cotrack {

Pose unicycle_derivative(const Pose& pose, const Velocity& u) {
  // (mb-01)
  return {u.v * std::cos(pose.theta), u.v * std::sin(pose.theta), u.omega};
}

Pose unicycle_arc(const Pose& pose, const Velocity& u, double dt) {
  const double a = 0.5 * u.omega * dt;
  // sin(a)/a by its Taylor series where the quotient would lose digits (|a| < 1e-4: the next
  // term, a^6/5040, is below 1e-27).
  const double sinc = std::abs(a) < 1e-4 ? 1.0 - a * a / 6.0 + a * a * a * a / 120.0 : std::sin(a) / a;
  const double s = u.v * dt * sinc;
  return {pose.x + s * std::cos(pose.theta + a), pose.y + s * std::sin(pose.theta + a), pose.theta + u.omega * dt};
}

Pose shift_by_offset(const Pose& pose, const Offset& offset) {
  return {pose.x - offset.px, pose.y - offset.py, pose.theta};
}

Pose unshift_by_offset(const Pose& shifted, const Offset& offset) {
  return {shifted.x + offset.px, shifted.y + offset.py, shifted.theta};
}

}  // namespace cotrack
