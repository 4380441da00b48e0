// The general simulator with differential-drive bases, measured (analysis/drive_metrics.hpp,
// analysis/run_metrics.hpp): the paper's loop still converges with saturation, and what the
// leader asks of a base. (The simulator's own drive tests are tests/sim/drive_test.cpp.)

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cotrack/analysis/drive_metrics.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "support/drive_scenarios.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack {
namespace {

using testing::paper_scenario;

using testing::straight_line;
using testing::wheels;
using testing::with_drive;

TEST(DriveRun, ThePaperScenarioWithSaturationStillConverges) {
  // Wheels up to 50 rad/s on r = 0.1 m: 5 m/s straight, above the leader's 4.07 m/s, so the
  // leader itself is within the drive and only the transient saturates.
  const Scenario s = with_drive(paper_scenario(Law::sampled), wheels(50));
  EXPECT_FALSE(leader_demand(s));
  RunMetrics metrics;
  DriveMetrics drive = DriveMetrics::of(s);
  simulate(s, [&](const Sample& x) {
    metrics.add(x.t, x.shifted_poses);
    drive.add(x.t, x.commanded);
  });
  EXPECT_LT(metrics.summary().final_max_error, 1e-3);
  int saturated = 0;
  for (const RobotDriveSummary& r : drive.summary()) {
    saturated += r.saturated_fraction > 0;
    EXPECT_EQ(r.saturated_fraction > 0, r.max_requested_wheel_speed_rad_s > 50.0) << r.id;
    EXPECT_LT(r.saturated_fraction, 0.5) << r.id;
    // At least what the leader's own motion needs, (2·4.0707 + 0.7646·0.5)/0.2 = 42.6 rad/s at t = 0.
    EXPECT_GE(r.max_requested_wheel_speed_rad_s, 42.6) << r.id;
  }
  EXPECT_GE(saturated, 1);
}

TEST(LeaderDemand, ALeaderFasterThanTheBaseIsReported) {
  const Scenario s = with_drive(paper_scenario(Law::sampled), wheels(30));  // 3 m/s < 4.07 m/s
  const auto d = leader_demand(s);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->robot, 1);
  EXPECT_EQ(d->t_s, 0.0);
  EXPECT_EQ(d->robots, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(d->requested_rad_s, requested_wheel_speed(wheels(30), {s.leader.v0(0), s.leader.omega0(0)}));
  EXPECT_GT(d->requested_rad_s, 30.0);
  EXPECT_FALSE(leader_demand(paper_scenario(Law::sampled)));  // no drive, nothing to say
}

TEST(LeaderDemand, TheLeadersWheelSpeedIsItsLargestOverTheRun) {
  // v0 = 0.5 + 0.1 t, ω0 = 0 over 10 s on r = 0.1 m: (2·1.5)/(0.2) = 15 rad/s at t = 10.
  Scenario s = straight_line(Law::sampled, "0.5 + 0.1*t", 10.0, 0.1);
  EXPECT_DOUBLE_EQ(leader_wheel_speed(s, wheels(20)), 15.0);
  s = with_drive(s, wheels(14));  // exceeded from v0 > 1.4, t > 9
  const auto d = leader_demand(s);
  ASSERT_TRUE(d);
  EXPECT_GT(d->t_s, 9.0);
  EXPECT_LE(d->t_s, 9.0 + 10.0 / 100);  // sampled on the 100 output intervals
}

}  // namespace
}  // namespace cotrack
