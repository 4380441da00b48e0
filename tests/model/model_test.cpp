// The model layer: (Tr-01), (mb-02), (error-sys) and Lemma 2 as identities.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cotrack/model/error_coordinates.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/model/rotation.hpp"

namespace cotrack {
namespace {

Pose random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-10, 10), ang(-20, 20);  // headings unwrapped
  return {pos(rng), pos(rng), ang(rng)};
}

TEST(Rotation, PreservesNormAndInvertsWithTransposedRotation) {
  std::mt19937 rng(1);
  for (int k = 0; k < 1000; ++k) {
    const Pose p = random_pose(rng);
    const RotatedPosition r = rotate_into_heading(p);
    EXPECT_NEAR(std::hypot(r.x_tilde, r.y_tilde), std::hypot(p.x, p.y), 1e-13);
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    EXPECT_NEAR(c * r.x_tilde - s * r.y_tilde, p.x, 1e-13);
    EXPECT_NEAR(s * r.x_tilde + c * r.y_tilde, p.y, 1e-13);
  }
}

TEST(Lemma2, WorldDifferenceIsRecoveredFromErrorCoordinatesToRounding) {
  std::mt19937 rng(2);
  double worst = 0;
  for (int k = 0; k < 10000; ++k) {
    const Pose follower = random_pose(rng), leader = random_pose(rng);
    const ErrorCoordinates e = error_coordinates(follower, leader);
    const PlanarVector d = world_difference_from_errors(e, leader);
    worst = std::max({worst, std::abs(d.x - (follower.x - leader.x)),
                      std::abs(d.y - (follower.y - leader.y))});
  }
  // Positions of magnitude 10: rounding of a few ulps of 10 (~1.8e-15 each).
  EXPECT_LT(worst, 2e-13);
}

TEST(Lemma2, ErrorCoordinatesVanishExactlyWhenPosesCoincide) {
  std::mt19937 rng(3);
  for (int k = 0; k < 100; ++k) {
    const Pose p = random_pose(rng);
    const ErrorCoordinates e = error_coordinates(p, p);
    EXPECT_EQ(e.xbar, 0.0);
    EXPECT_EQ(e.ybar, 0.0);
    EXPECT_EQ(e.thetabar, 0.0);
  }
}

TEST(Kinematics, RotatedDerivativeMatchesChainRuleOfTr01) {
  // d/dt (Tr-01) along (mb-01), by central differences, equals (mb-02).
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int k = 0; k < 200; ++k) {
    const Pose p = random_pose(rng);
    const Velocity in{u(rng), u(rng)};
    const double h = 1e-5;
    auto advance = [&](double dt) {  // exact unicycle flow for constant inputs
      if (in.omega == 0) return Pose{p.x + in.v * std::cos(p.theta) * dt, p.y + in.v * std::sin(p.theta) * dt, p.theta};
      const double th = p.theta + in.omega * dt;
      return Pose{p.x + in.v / in.omega * (std::sin(th) - std::sin(p.theta)),
                  p.y - in.v / in.omega * (std::cos(th) - std::cos(p.theta)), th};
    };
    const RotatedPosition rp = rotate_into_heading(advance(h)), rm = rotate_into_heading(advance(-h));
    const RotatedPosition d = rotated_derivative(rotate_into_heading(p), in);
    EXPECT_NEAR((rp.x_tilde - rm.x_tilde) / (2 * h), d.x_tilde, 1e-6);
    EXPECT_NEAR((rp.y_tilde - rm.y_tilde) / (2 * h), d.y_tilde, 1e-6);
    const Pose dp = unicycle_derivative(p, in);
    EXPECT_DOUBLE_EQ(dp.theta, in.omega);
  }
}

TEST(FormationOffset, ShiftIsUndoneExactlyAndKeepsHeading) {
  const Pose p{1.25, -3.5, 7.0};
  const Offset o{-1, 0.5};
  const Pose s = shift_by_offset(p, o);
  EXPECT_EQ(s.theta, p.theta);
  const Pose back = unshift_by_offset(s, o);
  EXPECT_EQ(back.x, p.x);
  EXPECT_EQ(back.y, p.y);
}

}  // namespace
}  // namespace cotrack
