// Kanayama's law (K2)/(K4) on the general simulator: the linearised decay (K3) of a straight
// line, the leader-to-all network it needs, and its sampled form.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cotrack/control/laws.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack {
namespace {

/// One robot with offset p behind a leader on the x axis at constant speed v_r (ω_0 = 0),
/// its shifted pose `start` (the leader starts at the origin, heading 0).
Scenario line(Law law, double v_r, Pose start, KanayamaGains g, double t_final, Offset p = {0.5, -0.25}) {
  Scenario s{"line",
             LeaderReference({0, 0, 0}, Expression::of_time(std::to_string(v_r), {"test", 0, "leader.v"}),
                             Expression::of_time("0", {"test", 0, "leader.omega"})),
             {{1, unshift_by_offset(start, p), p, std::nullopt}},
             Digraph(1, {{0, 1, 1.0}}),
             ControllerSpec{law, Gains{1.0, 0.5}, 0.04},
             SimulationSpec{t_final, 0.05, 1e-13, 1e-13},
             AnalysisSpec{},
             Imperfections{},
             0,
             "test",
             RuntimeSpec{},
             BodiesSpec{}};
  s.controller.kanayama = g;
  return s;
}

/// (K3)'s solution from e(0) = (a, b, c): e_x = a e^{−K_x t}; (e_y, e_θ) with ë_y + v_r K_θ ė_y +
/// v_r² K_y e_y = 0, e_y(0) = b, ė_y(0) = v_r c, e_θ = ė_y / v_r. Roots r_1,2 of
/// s² + v_r K_θ s + v_r² K_y: real and distinct, or double (critical damping).
TrackingErrors linearised(const TrackingErrors& e0, double v_r, const KanayamaGains& g, double t) {
  const double p = v_r * g.ktheta, q = v_r * v_r * g.ky, disc = p * p - 4 * q;
  const double b = e0.ey, d = v_r * e0.etheta;
  double y = 0, ydot = 0;
  if (disc == 0) {
    const double r = -p / 2, c1 = d - r * b;
    y = (b + c1 * t) * std::exp(r * t);
    ydot = (c1 + r * (b + c1 * t)) * std::exp(r * t);
  } else {
    const double r1 = (-p + std::sqrt(disc)) / 2, r2 = (-p - std::sqrt(disc)) / 2;
    const double A = (d - r2 * b) / (r1 - r2), B = b - A;
    y = A * std::exp(r1 * t) + B * std::exp(r2 * t);
    ydot = A * r1 * std::exp(r1 * t) + B * r2 * std::exp(r2 * t);
  }
  return {e0.ex * std::exp(-g.kx * t), y, ydot / v_r};
}

/// Largest |simulated (K1) − linearised (K3)| over the run, from initial errors ε·(1, −0.8, 0.6).
double deviation(double eps, double v_r, const KanayamaGains& g) {
  const TrackingErrors e0{eps, -0.8 * eps, 0.6 * eps};
  // The robot whose (K1) errors against the leader's pose (0, 0, 0) are e0.
  const double th = -e0.etheta;
  const Pose start{-(std::cos(th) * e0.ex - std::sin(th) * e0.ey), -(std::sin(th) * e0.ex + std::cos(th) * e0.ey), th};
  const TrackingErrors check = tracking_errors({0, 0, 0}, start);
  EXPECT_NEAR(check.ex, e0.ex, 1e-18);
  EXPECT_NEAR(check.ey, e0.ey, 1e-18);
  double worst = 0;
  simulate(line(Law::kanayama, v_r, start, g, 6.0), [&](const Sample& x) {
    const TrackingErrors e = tracking_errors(x.shifted_poses[0], x.shifted_poses[1]);
    const TrackingErrors l = linearised(e0, v_r, g, x.t);
    worst = std::max({worst, std::abs(e.ex - l.ex), std::abs(e.ey - l.ey), std::abs(e.etheta - l.etheta)});
  });
  return worst;
}

TEST(Kanayama, StraightLineFollowsTheLinearisedDecay) {
  // Critically damped (K_θ = 2√K_y) and overdamped; v_r = 1.5 m/s.
  for (const KanayamaGains g : {KanayamaGains{2.0, 4.0, 4.0}, KanayamaGains{1.0, 1.0, 3.0}}) {
    const double d1 = deviation(1e-3, 1.5, g), d2 = deviation(5e-4, 1.5, g);
    std::printf("K = (%g, %g, %g): max |sim - linearised| = %.3e (eps 1e-3), %.3e (eps 5e-4), ratio %.3f\n", g.kx,
                g.ky, g.ktheta, d1, d2, d1 / d2);
    // The linearisation drops terms of second order in ε: the deviation is O(ε²), so it is far
    // below ε and quarters when ε halves.
    EXPECT_LT(d1, 1e-2 * 1e-3);
    EXPECT_NEAR(d1 / d2, 4.0, 0.05);
  }
}

TEST(Kanayama, RobotsHearOnlyTheLeaderOneMessagePerRobotPerSample) {
  Scenario s = testing::paper_scenario(Law::kanayama_sampled);
  s.simulation.t_final_s = 2.0;
  const SimulationReport r = simulate(s, [](const Sample&) {});
  // Samples k = 0..50 (t_k = 0.04 k ≤ 2): the leader sends one message to each of the 4 robots.
  EXPECT_EQ(r.nodes[0].sent, 51u * 4u);
  for (int i = 1; i <= 4; ++i) {
    EXPECT_EQ(r.nodes[static_cast<std::size_t>(i)].sent, 0u) << i;
    EXPECT_EQ(r.nodes[static_cast<std::size_t>(i)].latched, 51u) << i;
  }
}

TEST(Kanayama, SampledLawConvergesToTheContinuousOneAsT0Shrinks) {
  // (K4) with T0 → 0 tends to (K2): the gap at t = 3 s shrinks about linearly in T0.
  const KanayamaGains g{2.0, 4.0, 4.0};
  const Pose start{-0.3, 0.2, 0.4};
  auto at_end = [&](Law law, double period) {
    Scenario s = line(law, 1.0, start, g, 3.0);
    s.controller.period_s = period;
    s.simulation.output_period_s = 0.5;
    return simulate_poses_at(s, 3.0)[1];
  };
  const Pose c = at_end(Law::kanayama, 0.04);
  auto gap = [&](double period) {
    const Pose p = at_end(Law::kanayama_sampled, period);
    return std::hypot(p.x - c.x, p.y - c.y);
  };
  const double g1 = gap(0.02), g2 = gap(0.01);
  std::printf("sampled vs continuous at t = 3 s: %.3e (T0 = 0.02), %.3e (T0 = 0.01)\n", g1, g2);
  EXPECT_GT(g1, 0.0);
  EXPECT_NEAR(g1 / g2, 2.0, 0.3);
}

}  // namespace
}  // namespace cotrack
