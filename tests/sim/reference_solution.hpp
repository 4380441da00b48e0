#pragma once
// An independent high-precision solution of the paper scenario, for the accuracy tests.
//
// It re-implements the closed loop from the paper's formulas directly — the adjacency
// weights a_ij, e_θi = Σ a_ij(θ_i − θ_j), e_x̃i = Σ a_ij(x̃_i − x̃_j), (cont-00)/(cont-000),
// (mb-01) — in long double, with the leader's v0, ω0 written out as C++ (not muparser),
// and integrates with Boost.Odeint's Runge–Kutta–Fehlberg 7(8) at a tolerance ~1000×
// tighter than the library's. Nothing of src/control or src/sim is called.

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <vector>

#include "cotrack/sim/scenario.hpp"

namespace cotrack::testing {

using Real = long double;

struct PaperLeaderLD {
  static Real v0(Real t) { return 4.0L + 1.0L / std::sqrt(100.0L * t + 200.0L); }
  static Real omega0(Real t) { return 0.8L - 1.0L / std::sqrt(400.0L * t + 800.0L); }
};

/// World poses (leader first) at t_end of the scenario's law, from the scenario's initial
/// state, with the paper leader above. Handles Law::continuous and Law::sampled.
inline std::vector<Pose> reference_poses_at(const Scenario& s, Real t_end, Real tol = 1e-16L) {
  namespace odeint = boost::numeric::odeint;
  using State = std::vector<Real>;
  const std::size_t n = static_cast<std::size_t>(s.num_robots());
  // Dense adjacency a[i][j], i = 1..n receives from j = 0..n.
  std::vector<std::vector<Real>> a(n + 1, std::vector<Real>(n + 1, 0.0L));
  for (const Edge& e : s.graph.edges()) a[static_cast<std::size_t>(e.to)][static_cast<std::size_t>(e.from)] = e.weight;
  const Real kv = s.controller.gains.kv, kw = s.controller.gains.komega;

  State x(3 * (n + 1));
  x[0] = s.leader.initial_pose().x, x[1] = s.leader.initial_pose().y, x[2] = s.leader.initial_pose().theta;
  for (std::size_t i = 1; i <= n; ++i) {
    const RobotSpec& r = s.robots[i - 1];
    x[3 * i] = static_cast<Real>(r.initial_pose.x) - r.offset.px;
    x[3 * i + 1] = static_cast<Real>(r.initial_pose.y) - r.offset.py;
    x[3 * i + 2] = r.initial_pose.theta;
  }
  auto feedback = [&](const State& z, std::vector<Real>& dv, std::vector<Real>& dw) {
    auto xt = [&](std::size_t j) { return std::cos(z[3 * j + 2]) * z[3 * j] + std::sin(z[3 * j + 2]) * z[3 * j + 1]; };
    for (std::size_t i = 1; i <= n; ++i) {
      Real et = 0, ex = 0;
      for (std::size_t j = 0; j <= n; ++j) {
        if (a[i][j] == 0) continue;
        et += a[i][j] * (z[3 * i + 2] - z[3 * j + 2]);
        ex += a[i][j] * (xt(i) - xt(j));
      }
      dv[i] = -kv * ex;
      dw[i] = -kw * et;
    }
  };
  std::vector<Real> dv(n + 1, 0), dw(n + 1, 0);
  const bool continuous = s.controller.law == Law::continuous;
  auto rhs = [&](const State& z, State& dz, Real t) {
    if (continuous) feedback(z, dv, dw);
    for (std::size_t i = 0; i <= n; ++i) {
      const Real v = PaperLeaderLD::v0(t) + (i ? dv[i] : 0), w = PaperLeaderLD::omega0(t) + (i ? dw[i] : 0);
      dz[3 * i] = v * std::cos(z[3 * i + 2]);
      dz[3 * i + 1] = v * std::sin(z[3 * i + 2]);
      dz[3 * i + 2] = w;
    }
  };
  using Stepper = odeint::runge_kutta_fehlberg78<State, Real>;
  if (continuous) {
    odeint::integrate_adaptive(odeint::make_controlled<Stepper>(tol, tol), rhs, x, 0.0L, t_end, 1e-3L);
  } else {
    const Real T0 = s.controller.period_s;
    for (long k = 0;; ++k) {
      const Real tk = k * T0;
      if (tk >= t_end) break;
      const Real tn = std::min<Real>((k + 1) * T0, t_end);
      feedback(x, dv, dw);  // latched at t_k (cont-000)
      odeint::integrate_adaptive(odeint::make_controlled<Stepper>(tol, tol), rhs, x, tk, tn, T0 / 4);
    }
  }
  std::vector<Pose> out(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const Real px = i ? s.robots[i - 1].offset.px : 0.0, py = i ? s.robots[i - 1].offset.py : 0.0;
    out[i] = {static_cast<double>(x[3 * i] + px), static_cast<double>(x[3 * i + 1] + py),
              static_cast<double>(x[3 * i + 2])};
  }
  return out;
}

}  // namespace cotrack::testing
