#include "cotrack/model/rotation.hpp"

namespace cotrack {

RotatedPosition rotated_derivative(const RotatedPosition& r, const Velocity& u) {
  // (mb-02)
  return {u.v + u.omega * r.y_tilde, -u.omega * r.x_tilde};
}

}  // namespace cotrack
