#include "cotrack/control/laws.hpp"

#include "cotrack/model/rotation.hpp"

namespace cotrack {

VirtualErrors virtual_errors(const LocalView& view) {
  const double x_tilde_i = rotate_into_heading(view.self).x_tilde;
  VirtualErrors e;
  for (const NeighbourPose& n : view.neighbours) {
    e.e_theta += n.weight * (view.self.theta - n.pose.theta);
    e.e_x_tilde += n.weight * (x_tilde_i - rotate_into_heading(n.pose).x_tilde);
  }
  return e;
}

ConsensusFeedback consensus_feedback(const LocalView& view) {
  const VirtualErrors e = virtual_errors(view);
  return {-view.gains.kv * e.e_x_tilde, -view.gains.komega * e.e_theta};
}

Velocity continuous_law(const LocalView& view) {
  // (cont-00)
  const ConsensusFeedback f = consensus_feedback(view);
  return {f.dv + view.leader.v0, f.domega + view.leader.omega0};
}

Velocity sampled_law(const ConsensusFeedback& latched, const LeaderBroadcast& now) {
  // (cont-000)
  return {latched.dv + now.v0, latched.domega + now.omega0};
}

Velocity naive_hold_law(const ConsensusFeedback& latched, const LeaderBroadcast& at_sample) {
  return {latched.dv + at_sample.v0, latched.domega + at_sample.omega0};
}

}  // namespace cotrack
