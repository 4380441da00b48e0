// The trigger (T1)-(T3) in RobotController: when a robot broadcasts, and what it predicts.

#include <gtest/gtest.h>

#include <cmath>

#include "cotrack/control/robot_controller.hpp"

namespace cotrack {
namespace {

const InNeighbour kFromLeader[] = {{0, 1.0}};

RobotControllerOptions with_trigger(double c0, double c1, double alpha, TriggerPredictor p) {
  RobotControllerOptions o;
  o.trigger = {TriggerRule::threshold, c0, c1, alpha, p};
  if (p == TriggerPredictor::leader)  // a made-up motion: the pose moves by +1 in x per second
    o.compensate = [](const Pose& q, double from, double to) { return Pose{q.x + (to - from), q.y, q.theta}; };
  return o;
}

TEST(TriggerController, HoldSendsWhenTheBroadcastMovesBeyondTheThreshold) {
  RobotController c(1, kFromLeader, with_trigger(0.5, 0.0, 0.0, TriggerPredictor::hold));
  c.broadcast_at(0, 0.0, {1.0, 0.0, 0.0});
  EXPECT_TRUE(c.decide_broadcast());  // always the first
  c.broadcast_at(1, 0.1, {1.4, 0.0, 0.0});  // x̃ = 1.4: 0.4 from the last message sent
  EXPECT_FALSE(c.decide_broadcast());
  c.broadcast_at(2, 0.2, {1.6, 0.0, 0.0});  // 0.6 from x̃ = 1 (still the basis)
  EXPECT_TRUE(c.decide_broadcast());
  c.broadcast_at(3, 0.3, {1.6, 0.0, 0.3});  // θ 0.3, x̃ = 1.6 cos 0.3: ‖·‖ = hypot(0.3, 0.0717) < 0.5
  EXPECT_FALSE(c.decide_broadcast());
  EXPECT_EQ(c.counters().broadcasts, 2u);
  EXPECT_EQ(c.counters().suppressed, 2u);
}

TEST(TriggerController, TheLeaderPredictorExplainsTheMotionItPredicts) {
  RobotController c(1, kFromLeader, with_trigger(0.05, 0.0, 0.0, TriggerPredictor::leader));
  c.broadcast_at(0, 0.0, {1.0, 0.0, 0.0});
  EXPECT_TRUE(c.decide_broadcast());
  c.broadcast_at(1, 1.0, {2.0, 0.0, 0.0});  // exactly where the predictor puts it
  EXPECT_FALSE(c.decide_broadcast());
  c.broadcast_at(2, 2.0, {3.1, 0.0, 0.0});  // 0.1 beyond the prediction 3.0
  EXPECT_TRUE(c.decide_broadcast());
}

TEST(TriggerController, TheThresholdDecaysAsC0PlusC1ExpMinusAlphaT) {
  const TriggerSpec t{TriggerRule::threshold, 0.1, 2.0, 0.5, TriggerPredictor::hold};
  EXPECT_DOUBLE_EQ(t.threshold_at(0.0), 2.1);
  EXPECT_DOUBLE_EQ(t.threshold_at(4.0), 0.1 + 2.0 * std::exp(-2.0));
  EXPECT_TRUE(triggers(t, {0.0, 0.2}, {0.0, 0.0}, 100.0));   // 0.2 > ~0.1
  EXPECT_FALSE(triggers(t, {0.0, 0.2}, {0.0, 0.0}, 0.0));    // 0.2 < 2.1
}

TEST(TriggerController, PeriodicAlwaysBroadcasts) {
  RobotController c(1, kFromLeader, RobotControllerOptions{});
  for (int k = 0; k < 3; ++k) {
    c.broadcast_at(k, 0.04 * k, {1.0, 0.0, 0.0});
    EXPECT_TRUE(c.decide_broadcast());
  }
}

TEST(TriggerController, RefusesInconsistentOptions) {
  RobotControllerOptions o = with_trigger(0.1, 0.0, 0.0, TriggerPredictor::hold);
  o.compensate = [](const Pose& q, double, double) { return q; };  // receivers would advance, not hold
  EXPECT_THROW(RobotController(1, kFromLeader, o), std::invalid_argument);
  RobotControllerOptions l = with_trigger(0.1, 0.0, 0.0, TriggerPredictor::leader);
  l.compensate = nullptr;
  EXPECT_THROW(RobotController(1, kFromLeader, l), std::invalid_argument);
  EXPECT_THROW(RobotController(1, kFromLeader, with_trigger(-1.0, 0.0, 0.0, TriggerPredictor::hold)),
               std::invalid_argument);
}

}  // namespace
}  // namespace cotrack
