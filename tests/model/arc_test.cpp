// A unicycle under constant inputs in closed form (model/arc.hpp), against RK4.

#include <gtest/gtest.h>

#include <cmath>

#include "cotrack/model/arc.hpp"

namespace cotrack {
namespace {

/// The unicycle (mb-01) under constant inputs by classical RK4 with a tiny step.
Pose rk4(Pose p, Velocity u, double tau, int steps) {
  const double h = tau / steps;
  for (int i = 0; i < steps; ++i) {
    const Pose k1 = unicycle_derivative(p, u);
    const Pose k2 = unicycle_derivative({p.x + h / 2 * k1.x, p.y + h / 2 * k1.y, p.theta + h / 2 * k1.theta}, u);
    const Pose k3 = unicycle_derivative({p.x + h / 2 * k2.x, p.y + h / 2 * k2.y, p.theta + h / 2 * k2.theta}, u);
    const Pose k4 = unicycle_derivative({p.x + h * k3.x, p.y + h * k3.y, p.theta + h * k3.theta}, u);
    p = {p.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x), p.y + h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
         p.theta + h / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta)};
  }
  return p;
}

TEST(Arc, MatchesTheUnicycleForAnyTurnRate) {
  const Pose start{0.3, -1.2, 2.0};
  for (double omega : {0.0, 1e-9, 1e-5, 0.3, -2.5, 40.0}) {
    const Velocity u{1.7, omega};
    const Pose a = advance_along_arc(start, u, 1.3), b = rk4(start, u, 1.3, 20000);
    // RK4's own rounding over 20000 steps: ~1e-12 of the magnitude (θ reaches 54 at ω = 40).
    EXPECT_NEAR(a.x, b.x, 1e-11 * (1 + std::abs(b.x))) << omega;
    EXPECT_NEAR(a.y, b.y, 1e-11 * (1 + std::abs(b.y))) << omega;
    EXPECT_NEAR(a.theta, b.theta, 1e-11 * (1 + std::abs(b.theta))) << omega;
  }
  // Two arcs of the same inputs are one arc.
  const Velocity u{0.8, 1.9};
  const Pose two = advance_along_arc(advance_along_arc(start, u, 0.4), u, 0.7), one = advance_along_arc(start, u, 1.1);
  EXPECT_NEAR(two.x, one.x, 1e-15 * 8);
  EXPECT_NEAR(two.y, one.y, 1e-15 * 8);
  EXPECT_NEAR(sinc(1e-5), std::sin(1e-5) / 1e-5, 2e-16);
  EXPECT_EQ(sinc(0.0), 1.0);
}

}  // namespace
}  // namespace cotrack
