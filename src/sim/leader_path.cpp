#include "cotrack/sim/leader_path.hpp"

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>

namespace cotrack {

std::vector<Pose> leader_path(const LeaderReference& leader, double horizon_s,
                              const LeaderPathOptions& options) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<double, 3>;
  auto rhs = [&](const State& x, State& dx, double t) {  // (re-01)
    const Pose d = unicycle_derivative({x[0], x[1], x[2]}, leader.input(t));
    dx = {d.x, d.y, d.theta};
  };
  const Pose& p0 = leader.initial_pose();
  State x{p0.x, p0.y, p0.theta};
  auto stepper = odeint::make_dense_output(options.abs_tolerance, options.rel_tolerance,
                                           odeint::runge_kutta_dopri5<State>());
  stepper.initialize(x, 0.0, std::min(1e-3, options.step_s));
  std::vector<Pose> out;
  const auto n = static_cast<std::size_t>(std::floor(horizon_s / options.step_s + 1e-9));
  State s;
  for (std::size_t k = 0; k <= n + 1; ++k) {
    double t = static_cast<double>(k) * options.step_s;
    if (k == n + 1) {
      if (t - options.step_s >= horizon_s) break;
      t = horizon_s;
    }
    t = std::min(t, horizon_s);
    while (stepper.current_time() < t) stepper.do_step(rhs);
    if (t == stepper.current_time()) s = stepper.current_state();
    else stepper.calc_state(t, s);
    out.push_back({s[0], s[1], s[2]});
  }
  return out;
}

Pose advance_along_leader(const LeaderReference& leader, const Pose& pose, double t_from_s, double t_to_s,
                          const LeaderPathOptions& options) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<double, 3>;
  auto rhs = [&](const State& x, State& dx, double t) {  // (mb-01) under (v0(t), ω0(t))
    const Pose d = unicycle_derivative({x[0], x[1], x[2]}, leader.input(t));
    dx = {d.x, d.y, d.theta};
  };
  State x{pose.x, pose.y, pose.theta};
  const double span = t_to_s - t_from_s;
  if (span == 0.0) return pose;
  odeint::integrate_adaptive(odeint::make_controlled(options.abs_tolerance, options.rel_tolerance,
                                                     odeint::runge_kutta_dopri5<State>()),
                             rhs, x, t_from_s, t_to_s, span / 4);
  return {x[0], x[1], x[2]};
}

Pose advance_with_leader_poses(const Pose& pose, const Pose& leader_from, const Pose& leader_to) {
  // (T3): the velocity of a unicycle under (v0, ω0) is the leader's rotated by δ, constant.
  const double delta = pose.theta - leader_from.theta;
  const double c = std::cos(delta), s = std::sin(delta);
  const double dx = leader_to.x - leader_from.x, dy = leader_to.y - leader_from.y;
  return {pose.x + c * dx - s * dy, pose.y + s * dx + c * dy, pose.theta + (leader_to.theta - leader_from.theta)};
}

}  // namespace cotrack
