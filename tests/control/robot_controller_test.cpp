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
  const LeaderBroadcast l{0.0, 4.0, 0.8};
  const LatchRecord& r = c.latch(l);
  EXPECT_EQ(r.heard, 2);
  EXPECT_EQ(r.left_out, 0);
  const ReceivedBroadcast in[] = {{1.0, broadcast_of(leader)}, {0.5, broadcast_of(three)}};
  const ConsensusFeedback f = consensus_feedback({broadcast_of(self), in, l, {1.0, 0.5}});
  EXPECT_EQ(c.feedback().dv, f.dv);
  EXPECT_EQ(c.feedback().domega, f.domega);
  // (cont-000): the leader's velocities stay exact between samples.
  const Velocity u = c.command({0.02, 4.5, 0.7});
  EXPECT_EQ(u.v, f.dv + 4.5);
  EXPECT_EQ(u.omega, f.domega + 0.7);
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
  const ReceivedBroadcast in[] = {{0.5, broadcast_of(three)}};
  EXPECT_EQ(c.feedback().domega, consensus_feedback({broadcast_of(self), in, {}, {1.0, 0.5}}).domega);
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
  ASSERT_NE(c.held_from(3), nullptr);
  EXPECT_EQ(c.held_from(3)->k, 5);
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
  EXPECT_NE(c.held_from(3), nullptr);
  EXPECT_EQ(c.held_from(0), nullptr);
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
