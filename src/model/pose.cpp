#include "cotrack/model/pose.hpp"

#include <cmath>

namespace cotrack {

Pose unicycle_derivative(const Pose& pose, const Velocity& u) {
  // (mb-01)
  return {u.v * std::cos(pose.theta), u.v * std::sin(pose.theta), u.omega};
}

Pose shift_by_offset(const Pose& pose, const Offset& offset) {
  return {pose.x - offset.px, pose.y - offset.py, pose.theta};
}

Pose unshift_by_offset(const Pose& shifted, const Offset& offset) {
  return {shifted.x + offset.px, shifted.y + offset.py, shifted.theta};
}

}  // namespace cotrack
