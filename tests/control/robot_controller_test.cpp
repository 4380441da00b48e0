// The per-robot controller: what it takes, what it refuses, and that its latch is the law.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "cotrack/control/robot_controller.hpp"

namespace cotrack {
namespace {

std::vector<InNeighbour> two_in_neighbours() { return {{0, 1.0}, {3, 0.5}}; }

RobotControllerOptions options(Law law = Law::sampled) {
  RobotControllerOptions o;
  o.law = law;
  o.gains = {1.0, 0.5};
  return o;
}

TEST(RobotController, LatchIsTheConsensusFeedbackOfTheLocalView) {
  RobotController c(2, two_in_neighbours(), options());
  const Pose self{1.0, 2.0, 0.3}, leader{0.0, 0.5, 0.1}, three{-1.0, 0.2, -0.4};
  c.receive(message_of(0, 0, 0.0, leader));
  c.receive(message_of(3, 0, 0.0, three));
  c.broadcast_at(0, 0.0, self);
  const LatchRecord& r = c.latch({0.0, 4.0, 0.8});
  EXPECT_EQ(r.heard, 2);
  EXPECT_EQ(r.left_out, 0);
  // (cont-000) by hand, a_20 = 1, a_23 = 0.5, k_v = 1, k_ω = 0.5, x̃ = cos θ x + sin θ y (Tr-01):
  //   x̃_2 = cos 0.3 + 2 sin 0.3 = 1.5463769…,  x̃_0 = 0.5 sin 0.1 = 0.0499167…,
  //   x̃_3 = −cos 0.4 − 0.2 sin 0.4 = −0.9989447…;
  //   e_θ2 = 1·(0.3 − 0.1) + 0.5·(0.3 + 0.4) = 0.55,  Δω = −0.5·0.55 = −0.275;
  //   e_x̃2 = 1·(x̃_2 − x̃_0) + 0.5·(x̃_2 − x̃_3) = 2.7691210…,  Δv = −e_x̃2.
  const double x2 = std::cos(0.3) * 1.0 + std::sin(0.3) * 2.0, x0 = std::sin(0.1) * 0.5,
               x3 = -std::cos(0.4) - std::sin(0.4) * 0.2;
  const double dv = -(1.0 * (x2 - x0) + 0.5 * (x2 - x3)), domega = -0.5 * (1.0 * 0.2 + 0.5 * 0.7);
  EXPECT_NEAR(c.feedback().dv, dv, 1e-15);
  EXPECT_NEAR(c.feedback().dv, -2.7691209765813, 1e-12);
  EXPECT_NEAR(c.feedback().domega, domega, 1e-16);
  EXPECT_NEAR(c.feedback().domega, -0.275, 1e-15);
  // (cont-000): the leader's velocities stay exact between samples.
  const Velocity u = c.command({0.02, 4.5, 0.7});
  EXPECT_EQ(u.v, c.feedback().dv + 4.5);
  EXPECT_EQ(u.omega, c.feedback().domega + 0.7);
}

TEST(RobotController, NaiveHoldFreezesTheLeaderVelocitiesAtTheSample) {
  RobotController c(2, two_in_neighbours(), options(Law::naive_hold));
  c.broadcast_at(0, 0.0, {0, 0, 0});
  c.latch({0.0, 4.0, 0.8});
  const Velocity u = c.command({0.02, 4.5, 0.7});
  EXPECT_EQ(u.v, c.feedback().dv + 4.0);
  EXPECT_EQ(u.omega, c.feedback().domega + 0.8);
}

TEST(RobotController, UnheardNeighboursAreLeftOutOfTheSums) {
  RobotController c(2, two_in_neighbours(), options());
  const Pose self{1.0, 2.0, 0.3}, three{-1.0, 0.2, -0.4};
  c.receive(message_of(3, 0, 0.0, three));
  c.broadcast_at(0, 0.0, self);
  const LatchRecord& r = c.latch({0.0, 4.0, 0.8});
  EXPECT_EQ(r.heard, 1);
  EXPECT_EQ(r.left_out, 1);
  // Robot 3 alone (a_23 = 0.5): Δω = −0.5·0.5·(0.3 + 0.4) = −0.175,
  // Δv = −0.5·(x̃_2 − x̃_3) = −0.5·(1.5463769… + 0.9989447…) = −1.2726608….
  EXPECT_NEAR(c.feedback().domega, -0.175, 1e-15);
  EXPECT_NEAR(c.feedback().dv, -0.5 * (std::cos(0.3) + 2 * std::sin(0.3) + std::cos(0.4) + 0.2 * std::sin(0.4)), 1e-15);
  EXPECT_NEAR(c.feedback().dv, -1.27266078245645, 1e-12);
}

TEST(RobotController, RefusesWhatIsNotAnInNeighbourNonFiniteOrOutOfIndexRange) {
  RobotControllerOptions o = options();
  o.max_index_gap = 5;
  RobotController c(2, two_in_neighbours(), o);
  EXPECT_EQ(c.receive(message_of(1, 0, 0.0, {0, 0, 0})), Receipt::not_in_neighbour);
  BroadcastMessage bad = message_of(3, 0, 0.0, {0, 0, 0});
  bad.pose.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.receive(bad), Receipt::non_finite);
  c.broadcast_at(10, 0.4, {0, 0, 0});
  c.latch({0.4, 4, 0.8});
  EXPECT_EQ(c.receive(message_of(3, 100, 4.0, {0, 0, 0})), Receipt::index_out_of_range);
  EXPECT_EQ(c.receive(message_of(3, 9, 0.36, {0, 0, 0})), Receipt::accepted);
  EXPECT_EQ(c.counters().ignored, 3u);
  EXPECT_EQ(c.counters().received, 1u);
}

TEST(RobotController, KeepsTheNewestMessageWhenDeliveriesAreReordered) {
  RobotController c(2, two_in_neighbours(), options());
  EXPECT_EQ(c.receive(message_of(3, 5, 0.20, {5, 0, 0})), Receipt::accepted);
  EXPECT_EQ(c.receive(message_of(3, 4, 0.16, {4, 0, 0})), Receipt::superseded);
  ASSERT_TRUE(c.held_from(3));
  EXPECT_EQ(c.held_from(3)->k, 5);
  EXPECT_EQ(c.held_from(3)->pose.x, 5.0);
}

TEST(RobotController, StaleNeighboursAreLeftOutUntilTheySpeakAgain) {
  RobotControllerOptions o = options();
  o.stale_after_s = 0.1;
  RobotController c(2, two_in_neighbours(), o);
  c.receive(message_of(0, 0, 0.0, {0, 0, 0}));
  c.receive(message_of(3, 0, 0.0, {1, 0, 0}));
  c.broadcast_at(0, 0.0, {0, 0, 0});
  EXPECT_EQ(c.latch({0.0, 4, 0.8}).heard, 2);
  c.receive(message_of(0, 5, 0.2, {0, 0, 0}));  // robot 3 falls silent
  c.broadcast_at(5, 0.2, {0, 0, 0});
  const LatchRecord& r = c.latch({0.2, 4, 0.8});
  EXPECT_EQ(r.heard, 1);
  ASSERT_EQ(r.became_stale.size(), 1u);
  EXPECT_EQ(r.became_stale[0], 3);
  c.receive(message_of(3, 6, 0.24, {1, 0, 0}));
  c.broadcast_at(6, 0.24, {0, 0, 0});
  const LatchRecord& back = c.latch({0.24, 4, 0.8});
  EXPECT_EQ(back.heard, 2);  // robot 0's message is 0.04 s old: within 0.1
  ASSERT_EQ(back.recovered.size(), 1u);
  EXPECT_EQ(back.recovered[0], 3);
  EXPECT_NEAR(back.max_age_s, 0.04, 1e-15);
}

TEST(RobotController, CompensationAdvancesADelayedMessageToTheLatchInstant) {
  RobotControllerOptions o = options();
  // A made-up predictor: the sender moved 2 m/s along x.
  o.compensate = [](const Pose& p, double from, double to) { return Pose{p.x + 2.0 * (to - from), p.y, p.theta}; };
  RobotController c(2, std::vector<InNeighbour>{{0, 1.0}}, o);
  c.receive(message_of(0, 0, 0.0, {0.0, 0.0, 0.0}));
  c.broadcast_at(1, 0.5, {1.0, 0.0, 0.0});
  c.latch({0.5, 2.0, 0.0});
  EXPECT_EQ(c.feedback().dv, 0.0);  // the leader predicted at x = 1: no error left
}

TEST(RobotController, ChangingTheInNeighboursKeepsWhatItHeardFromThoseWhoStay) {
  RobotController c(2, two_in_neighbours(), options());
  c.receive(message_of(3, 0, 0.0, {1, 0, 0}));
  const std::vector<InNeighbour> now{{1, 1.0}, {3, 0.5}};
  c.set_in_neighbours(now);
  ASSERT_TRUE(c.held_from(3));
  EXPECT_EQ(c.held_from(3)->pose.x, 1.0);
  EXPECT_FALSE(c.held_from(0));
  EXPECT_FALSE(c.held_from(1));  // new: not heard yet
  EXPECT_EQ(c.receive(message_of(0, 1, 0.04, {0, 0, 0})), Receipt::not_in_neighbour);
}

TEST(HoldPolicy, OneTypeForTheThreeLaws) {
  const ConsensusFeedback f{0.25, -0.5};
  const LeaderBroadcast at{0.0, 4.0, 0.8}, now{0.01, 4.1, 0.7};
  EXPECT_EQ(HoldPolicy(Law::sampled).command(f, at, now).v, 0.25 + 4.1);
  EXPECT_EQ(HoldPolicy(Law::continuous).command(f, at, now).omega, -0.5 + 0.7);
  EXPECT_EQ(HoldPolicy(Law::naive_hold).command(f, at, now).v, 0.25 + 4.0);
  EXPECT_TRUE(HoldPolicy(Law::continuous).continuous());
  EXPECT_TRUE(HoldPolicy(Law::naive_hold).holds_leader());
}

}  // namespace
}  // namespace cotrack
