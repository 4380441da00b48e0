#include "cotrack/model/arc.hpp"

#include <cmath>

namespace cotrack {

double sinc(double u) noexcept {
  if (std::abs(u) < 1e-4) {
    const double u2 = u * u;
    return 1.0 - u2 / 6.0 * (1.0 - u2 / 20.0);
  }
  return std::sin(u) / u;
}

Pose advance_along_arc(const Pose& pose, const Velocity& u, double tau) noexcept {
  const double half_turn = 0.5 * u.omega * tau;
  const double chord = u.v * tau * sinc(half_turn);
  const double mid = pose.theta + half_turn;
  return {pose.x + chord * std::cos(mid), pose.y + chord * std::sin(mid), pose.theta + u.omega * tau};
}

}  // namespace cotrack
