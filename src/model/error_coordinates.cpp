#include "cotrack/model/error_coordinates.hpp"

#include <cmath>

namespace cotrack {

ErrorCoordinates error_coordinates(const Pose& shifted_follower, const Pose& leader) {
  const RotatedPosition ri = rotate_into_heading(shifted_follower);
  const RotatedPosition r0 = rotate_into_heading(leader);
  return {ri.x_tilde - r0.x_tilde, ri.y_tilde - r0.y_tilde,
          shifted_follower.theta - leader.theta};
}

ErrorCoordinates error_derivative(const Pose& shifted_follower, const Pose& leader,
                                  const Velocity& ui, const Velocity& u0) {
  // (error-sys)
  const RotatedPosition ri = rotate_into_heading(shifted_follower);
  const ErrorCoordinates e = error_coordinates(shifted_follower, leader);
  const double dw = ui.omega - u0.omega;
  return {dw * ri.y_tilde + u0.omega * e.ybar + ui.v - u0.v,
          -dw * ri.x_tilde - u0.omega * e.xbar, dw};
}

PlanarVector world_difference_from_errors(const ErrorCoordinates& e, const Pose& leader) {
  // Lemma 2: [x_i − x_0; y_i − y_0] = R(θ_i)[x̄; ȳ] − R(θ_i) M(θ_i, θ_0) [x_0; y_0].
  const double th_i = e.thetabar + leader.theta;
  const double ci = std::cos(th_i), si = std::sin(th_i);
  const double dc = ci - std::cos(leader.theta);
  const double ds = si - std::sin(leader.theta);
  const double mx = dc * leader.x + ds * leader.y;   // first row of M times p_0
  const double my = -ds * leader.x + dc * leader.y;  // second row
  const double bx = e.xbar - mx;
  const double by = e.ybar - my;
  return {ci * bx - si * by, si * bx + ci * by};
}

}  // namespace cotrack
