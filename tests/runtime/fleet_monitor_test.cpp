// `cotrack monitor`'s computation (runtime/fleet_monitor.hpp) on constructed inputs: the
// formation errors as errors.csv has them, and the rules stale, sampling and error firing —
// or not — where hand-counted.

#include "cotrack/runtime/fleet_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/paper_scenario.hpp"

namespace cotrack::runtime {
namespace {

constexpr double T0 = 0.04;

/// The paper's scenario: T0 = 0.04 s, stale_after 0.12 s, gather (the sampling tolerance)
/// 0.004 s, senders 0..4.
struct Fleet {
  Scenario s = testing::paper_scenario(Law::sampled);
  /// The twin (monitor_rules_test.cpp tests it) would compare these made-up poses with the
  /// paper's run: off here.
  FleetMonitor m{s, MonitorLimits::of(s), TheoryOptions{.twin = false}};

  /// Every node's odometry at t: the leader on the x axis at 4 m/s, each robot exactly at its
  /// offset from it (E = 0), robot `displaced` moved by dx; the leader's twist says the
  /// paper's ω0(t), persistently exciting (rule pe).
  void odometry(double t, int displaced = 0, double dx = 0.0) {
    m.on_odometry(0, t, 4 * t, 0.0, 0.0, {4.0, testing::paper_omega0(t)});
    for (const RobotSpec& r : s.robots)
      m.on_odometry(r.id, t, 4 * t + r.offset.px + (r.id == displaced ? dx : 0.0), r.offset.py, 0.0, {4.0, 0.0});
  }
  /// Every sender's broadcast of sample k, stamped k·T0, except `silent`.
  void broadcasts(std::int64_t k, int silent = -1) {
    for (const int j : m.senders())
      if (j != silent) m.on_broadcast(j, k, static_cast<double>(k) * T0, static_cast<double>(k) * T0 + 1e-4);
  }
};

TEST(FleetMonitor, TheLimitsAreTheScenariosAndTheSendersAreTheEdgesSources) {
  Fleet f;
  const MonitorLimits& l = f.m.limits();
  EXPECT_DOUBLE_EQ(l.period_s, 0.04);
  EXPECT_DOUBLE_EQ(l.stale_after_s, 0.12);        // runtime.stale_after: 3·T0
  EXPECT_DOUBLE_EQ(l.sampling_tolerance_s, 0.004);  // runtime.gather: T0/10
  EXPECT_DOUBLE_EQ(l.error_limit, 1e6);           // simulation.divergence_bound
  EXPECT_EQ(f.m.senders(), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(is_monitor_rule("stale"));
  EXPECT_TRUE(is_monitor_rule("sampling"));
  EXPECT_TRUE(is_monitor_rule("error"));
  EXPECT_TRUE(is_monitor_rule("foreign"));
  EXPECT_FALSE(is_monitor_rule("bogus"));
}

TEST(FleetMonitor, EachForeignWriterFiresOnceWithItsDetailAtTheNextAdvance) {
  Fleet f;
  f.m.on_foreign(0.5, 3, "rt/robot3/cmd_vel", "foreign writer on rt/robot3/cmd_vel: …");
  f.m.on_foreign(0.7, 3, "rt/robot3/cmd_vel", "another");
  f.m.on_foreign(0.7, 2, "rt/robot2/cotrack/broadcast", "a forger");
  const std::vector<MonitorEvent> e = f.m.advance(0.0);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].rule, "foreign");
  EXPECT_EQ(e[0].robot, 3);
  EXPECT_EQ(e[0].value, 1.0);  // the first on its topic
  EXPECT_EQ(e[1].value, 2.0);
  EXPECT_EQ(e[2].value, 1.0);
  EXPECT_EQ(e[0].limit, 0.0);
  EXPECT_EQ(e[2].detail, "a forger");
  EXPECT_EQ(f.m.violations("foreign"), 3u);
  EXPECT_TRUE(f.m.advance(0.0).empty());  // handed out once
  EXPECT_EQ(f.m.events().size(), 3u);
}

TEST(FleetMonitor, ACleanFleetRaisesNoAlarm) {
  Fleet f;
  for (std::int64_t k = 0; k <= 100; ++k) f.odometry(static_cast<double>(k) * T0), f.broadcasts(k);
  EXPECT_TRUE(f.m.advance(4.0).empty());
  EXPECT_EQ(f.m.samples(), 101u);
  EXPECT_EQ(f.m.skipped(), 0u);
  ASSERT_TRUE(f.m.last());
  EXPECT_NEAR(f.m.last()->t, 4.0, 1e-12);
  EXPECT_NEAR(f.m.last()->max_error, 0.0, 1e-12);
  for (const char* r : kMonitorRules) EXPECT_EQ(f.m.violations(r), 0u) << r;
  for (const SenderStats& st : f.m.sender_stats()) {
    EXPECT_EQ(st.broadcasts, 101u);
    EXPECT_EQ(st.intervals_s.size(), 100u);
    EXPECT_NEAR(st.max_age_s, 0.0, 1e-9);  // each sample's broadcast stamped t_k itself
    EXPECT_NEAR(st.latencies_s.front(), 1e-4, 1e-12);
  }
}

TEST(FleetMonitor, ASilentRobotGoesStaleOnceAtTheFirstSampleBeyondStaleAfterAndAgainAfterItSpoke) {
  Fleet f;
  // Robot 3 broadcasts up to k = 50 (t = 2.0), is silent until k = 80, then speaks to k = 90.
  for (std::int64_t k = 0; k <= 120; ++k) {
    f.odometry(static_cast<double>(k) * T0);
    f.broadcasts(k, (k > 50 && k < 80) || k > 90 ? 3 : -1);
  }
  const std::vector<MonitorEvent> ev = f.m.advance(4.8);
  ASSERT_EQ(ev.size(), 2u);
  // Age at t_k = t_k − 2.0: 0.12 at 2.12 (not beyond), 0.16 at 2.16: stale there.
  EXPECT_EQ(ev[0].rule, "stale");
  EXPECT_EQ(ev[0].robot, 3);
  EXPECT_NEAR(ev[0].t_s, 2.16, 1e-9);
  EXPECT_NEAR(ev[0].value, 0.16, 1e-9);
  EXPECT_DOUBLE_EQ(ev[0].limit, 0.12);
  // Heard again at 3.2; silent after 3.6: stale again at 3.76.
  EXPECT_EQ(ev[1].robot, 3);
  EXPECT_NEAR(ev[1].t_s, 3.76, 1e-9);
  // Violations: 2.16..3.16 (26 samples) and 3.76..4.8 (27 samples).
  EXPECT_EQ(f.m.violations("stale"), 26u + 27u);
  EXPECT_EQ(f.m.violations("sampling"), 0u);  // the interval after a gap is not a sampling interval
  EXPECT_EQ(f.m.sender_stats()[3].gaps, 29u);
}

TEST(FleetMonitor, ARobotNeverHeardIsStaleFromTheOrigin) {
  Fleet f;
  for (std::int64_t k = 0; k <= 10; ++k) f.odometry(static_cast<double>(k) * T0), f.broadcasts(k, 2);
  const std::vector<MonitorEvent> ev = f.m.advance(0.4);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].robot, 2);
  EXPECT_NEAR(ev[0].t_s, 0.16, 1e-9);
}

TEST(FleetMonitor, ASampleOffT0ByMoreThanTheToleranceFiresOnceAndOneWithinDoesNot) {
  Fleet f;
  for (std::int64_t k = 0; k <= 60; ++k) {
    f.odometry(static_cast<double>(k) * T0);
    for (const int j : f.m.senders()) {
      double stamp = static_cast<double>(k) * T0;
      if (j == 2 && k == 30) stamp += 0.01;   // intervals 0.05, 0.03: both off by 0.01 > 0.004
      if (j == 4 && k == 40) stamp += 0.003;  // off by 0.003: within
      f.m.on_broadcast(j, k, stamp, stamp);
    }
  }
  const std::vector<MonitorEvent> ev = f.m.advance(2.4);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].rule, "sampling");
  EXPECT_EQ(ev[0].robot, 2);
  EXPECT_NEAR(ev[0].t_s, 1.21, 1e-9);
  EXPECT_NEAR(ev[0].value, 0.01, 1e-9);
  EXPECT_DOUBLE_EQ(ev[0].limit, 0.004);
  EXPECT_EQ(f.m.violations("sampling"), 2u);
  EXPECT_NEAR(f.m.sender_stats()[2].offsets_s[30], 0.01, 1e-12);
}

TEST(FleetMonitor, TheErrorIsErrorsCsvsAndFiresWhenEPassesTheLimit) {
  Fleet f;
  MonitorLimits l = MonitorLimits::of(f.s);
  l.error_limit = 1.0;
  FleetMonitor m(f.s, l, TheoryOptions{.twin = false});
  for (std::int64_t k = 0; k <= 50; ++k) {
    const double t = static_cast<double>(k) * T0;
    // Robot 4 is 2 m ahead of its place from t = 1 to t = 1.4, 0.5 m later.
    const double dx = k >= 25 && k <= 35 ? 2.0 : k > 35 ? 0.5 : 0.0;
    m.on_odometry(0, t, 4 * t, 0.0, 0.0, {4.0, 0.0});
    for (const RobotSpec& r : f.s.robots)
      m.on_odometry(r.id, t, 4 * t + r.offset.px + (r.id == 4 ? dx : 0.0), r.offset.py, 0.0, {4.0, 0.0});
    for (const int j : m.senders()) m.on_broadcast(j, k, t, t);
  }
  const std::vector<MonitorEvent> ev = m.advance(2.0);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].rule, "error");
  EXPECT_EQ(ev[0].robot, 4);
  EXPECT_NEAR(ev[0].t_s, 1.0, 1e-12);
  EXPECT_NEAR(ev[0].value, 2.0, 1e-9);
  EXPECT_EQ(m.violations("error"), 11u);
  ASSERT_TRUE(m.last());
  EXPECT_NEAR(m.last()->errors[3].ex, 0.5, 1e-9);  // (x_4 − x_0 − p^x, …)
  EXPECT_NEAR(m.last()->errors[3].ey, 0.0, 1e-12);
  EXPECT_NEAR(m.last()->max_error, 0.5, 1e-9);
  EXPECT_NEAR(m.peak_error(), 2.0, 1e-9);
}

TEST(FleetMonitor, ItWaitsForEveryNodesOdometryAndSkipsInstantsBeforeANodesFirst) {
  Fleet f;
  for (std::int64_t k = 0; k <= 25; ++k) f.odometry(static_cast<double>(k) * T0), f.broadcasts(k);
  EXPECT_TRUE(f.m.advance(10.0).empty());
  EXPECT_EQ(f.m.samples(), 26u);  // t = 0 .. 1.0: not beyond the odometry
  EXPECT_EQ(f.m.next_k(), 26);

  Fleet g;
  for (std::int64_t k = 0; k <= 25; ++k) {
    const double t = static_cast<double>(k) * T0;
    g.m.on_odometry(0, t, 4 * t, 0.0, 0.0, {4.0, 0.0});
    for (const RobotSpec& r : g.s.robots)
      if (r.id != 2 || k >= 10) g.m.on_odometry(r.id, t, 4 * t + r.offset.px, r.offset.py, 0.0, {4.0, 0.0});
    g.broadcasts(k);
  }
  g.m.advance(1.0);
  EXPECT_EQ(g.m.skipped(), 10u);
  EXPECT_EQ(g.m.samples(), 16u);
}

TEST(FleetMonitor, BroadcastsOfNoSenderOrNotNewerAreIgnored) {
  Fleet f;
  EXPECT_TRUE(f.m.on_broadcast(1, 5, 0.2, 0.2));
  EXPECT_FALSE(f.m.on_broadcast(1, 5, 0.2, 0.2));
  EXPECT_FALSE(f.m.on_broadcast(1, 4, 0.16, 0.16));
  EXPECT_FALSE(f.m.on_broadcast(9, 1, 0.04, 0.04));
  EXPECT_EQ(f.m.sender_stats()[1].broadcasts, 1u);
}

}  // namespace
}  // namespace cotrack::runtime
