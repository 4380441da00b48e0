// scenarios/turtlebot3.yaml on the general simulator with its differential-drive bases: every
// robot saturated at first, the formation settled by the end (tests/sim/drive_test.cpp,
// tests/analysis/drive_run_test.cpp: the same on scenarios built in code).

#include <gtest/gtest.h>

#include "cotrack/analysis/drive_metrics.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/closed_loop.hpp"

namespace cotrack {
namespace {

TEST(DriveRun, TheTurtleBot3ScenarioConvergesWithSaturationOn) {
  // scenarios/turtlebot3.yaml: the leader within the Burger's limits, every robot saturated
  // at first, and the formation settled by the end (docs/drive.md: 92.3 s).
  const Scenario s = load_scenario_file(COTRACK_SOURCE_DIR "/scenarios/turtlebot3.yaml");
  ASSERT_TRUE(s.any_drive());
  EXPECT_FALSE(leader_demand(s));
  RunMetrics metrics;
  DriveMetrics drive = DriveMetrics::of(s);
  simulate(s, [&](const Sample& x) {
    metrics.add(x.t, x.shifted_poses);
    drive.add(x.t, x.commanded);
  });
  const RunSummary m = metrics.summary();
  EXPECT_LT(m.final_max_error, 1e-5);
  ASSERT_TRUE(m.settling_time_s);
  EXPECT_LT(*m.settling_time_s, s.simulation.t_final_s);
  for (const RobotDriveSummary& r : drive.summary()) {
    EXPECT_GT(r.saturated_fraction, 0.01) << r.id;
    EXPECT_GT(r.max_requested_wheel_speed_rad_s, s.robots[0].drive->max_wheel_speed_rad_s) << r.id;
  }
}

}  // namespace
}  // namespace cotrack
