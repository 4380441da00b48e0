// Kanayama's law (K1)/(K2)/(K4) through RobotController, the seam every caller uses.

#include <gtest/gtest.h>

#include <cmath>

#include "cotrack/control/robot_controller.hpp"

namespace cotrack {
namespace {

const InNeighbour kLeaderOnly[] = {{0, 1.0}};

RobotControllerOptions kanayama(Law law) {
  RobotControllerOptions o;
  o.law = law;
  o.tracking = {3.0, 5.0, 7.0};
  return o;
}

TEST(KanayamaController, LatchesTheErrorsOfItsPoseAgainstTheLeadersAndCommandsK4) {
  RobotController c(2, kLeaderOnly, kanayama(Law::kanayama_sampled));
  // Robot (shifted) at (1, 1) heading π/2; leader at (1.5, 3), heading π/2 + 0.3.
  const double h = std::numbers::pi / 2;
  c.receive(message_of(0, 4, 0.16, {1.5, 3.0, h + 0.3}));
  c.broadcast_at(4, 0.16, {1.0, 1.0, h});
  c.latch({0.16, 2.0, 0.1});
  // In the robot's frame (heading +y): ahead is +y, left is −x. Reference ahead by 2, right by 0.5.
  EXPECT_NEAR(c.tracking_errors().ex, 2.0, 1e-15);
  EXPECT_NEAR(c.tracking_errors().ey, -0.5, 1e-15);
  EXPECT_NEAR(c.tracking_errors().etheta, 0.3, 1e-15);
  // Between samples the errors stay latched, the reference velocities are those of now (K4).
  const Velocity u = c.command({0.2, 3.0, -0.4});
  EXPECT_NEAR(u.v, 3.0 * std::cos(0.3) + 3.0 * 2.0, 1e-14);
  EXPECT_NEAR(u.omega, -0.4 + 3.0 * (5.0 * -0.5 + 7.0 * std::sin(0.3)), 1e-14);
  EXPECT_EQ(c.last_latch().heard, 1);
}

TEST(KanayamaController, WithoutTheLeaderItCommandsTheReferenceVelocities) {
  RobotController c(1, kLeaderOnly, kanayama(Law::kanayama_sampled));
  c.broadcast_at(0, 0.0, {4.0, -2.0, 1.0});
  c.latch({0.0, 1.5, 0.2});
  const Velocity u = c.command({0.01, 1.25, 0.3});
  EXPECT_EQ(u.v, 1.25);
  EXPECT_EQ(u.omega, 0.3);
  EXPECT_EQ(c.last_latch().left_out, 1);
}

TEST(KanayamaController, RefusesNonPositiveGains) {
  RobotControllerOptions o = kanayama(Law::kanayama);
  o.tracking.ky = 0.0;
  EXPECT_THROW(RobotController(1, kLeaderOnly, o), std::invalid_argument);
  // The paper's laws ignore Kanayama's gains.
  o.law = Law::sampled;
  EXPECT_NO_THROW(RobotController(1, kLeaderOnly, o));
}

TEST(KanayamaController, HearsTheLeaderAndOnlyTheLeader) {
  const InNeighbour graph[] = {{0, 1.0}, {3, 1.0}};
  EXPECT_THROW(RobotController(1, graph, kanayama(Law::kanayama_sampled)), std::invalid_argument);
  const InNeighbour neighbour_only[] = {{3, 1.0}};
  EXPECT_THROW(RobotController(1, neighbour_only, kanayama(Law::kanayama)), std::invalid_argument);
}

TEST(KanayamaController, IsHeldLikeTheContinuousLawWithoutAPeriod) {
  EXPECT_TRUE(HoldPolicy(Law::kanayama).continuous());
  EXPECT_FALSE(HoldPolicy(Law::kanayama_sampled).continuous());
  EXPECT_TRUE(HoldPolicy(Law::kanayama_sampled).tracks_reference());
  EXPECT_FALSE(HoldPolicy(Law::sampled).tracks_reference());
}

}  // namespace
}  // namespace cotrack
