#include "cotrack/model/rotation.hpp"

#include <cmath>

namespace cotrack {

RotatedPosition rotate_into_heading(const Pose& pose) {
  // (Tr-01)
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  return {c * pose.x + s * pose.y, -s * pose.x + c * pose.y};
}

RotatedPosition rotated_derivative(const RotatedPosition& r, const Velocity& u) {
  // (mb-02)
  return {u.v + u.omega * r.y_tilde, -u.omega * r.x_tilde};
}

}  // namespace cotrack
