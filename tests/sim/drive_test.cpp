// The general simulator with differential-drive bases: the plant saturates the law's command
// at every instant (model/drive.hpp), the law's own command is unchanged.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cotrack/sim/closed_loop.hpp"
#include "support/drive_scenarios.hpp"
#include "support/paper_scenario.hpp"
#include "support/sim_record.hpp"

namespace cotrack {
namespace {

using testing::paper_scenario;
using testing::record_simulation;
using testing::SimRecord;


using testing::straight_line;
using testing::wheels;
using testing::with_drive;

TEST(DriveRun, AHugeLimitIsTheUnsaturatedRunBitForBit) {
  // apply_drive returns the command itself when no wheel exceeds its limit, so no bit moves.
  for (Law law : {Law::sampled, Law::continuous, Law::naive_hold}) {
    Scenario s = paper_scenario(law);
    s.simulation.t_final_s = 10;
    const SimRecord plain = record_simulation(s);
    const SimRecord huge = record_simulation(with_drive(s, wheels(1e300)));
    ASSERT_EQ(plain.t.size(), huge.t.size());
    for (std::size_t j = 0; j < plain.t.size(); ++j)
      for (std::size_t i = 0; i < plain.poses[j].size(); ++i) {
        ASSERT_EQ(plain.poses[j][i].x, huge.poses[j][i].x) << law_name(law) << " t = " << plain.t[j];
        ASSERT_EQ(plain.poses[j][i].y, huge.poses[j][i].y);
        ASSERT_EQ(plain.poses[j][i].theta, huge.poses[j][i].theta);
        ASSERT_EQ(plain.inputs[j][i].v, huge.inputs[j][i].v);
      }
  }
}

TEST(DriveRun, ASaturatedStraightLineRunsAtTheLimitExactly) {
  // The leader runs at 2 m/s, the base can do 1 m/s: the robot falls behind, its law asks for
  // ever more (v = 2 + k_v·(lag)), both wheels stay clipped at m and it runs at r·m = 1 m/s.
  for (Law law : {Law::sampled, Law::continuous}) {
    const Scenario s = with_drive(straight_line(law, "2", 5.0, 0.1), wheels(10));
    const SimRecord r = record_simulation(s);
    const double limit = s.robots[0].drive->max_speed();
    for (std::size_t j = 0; j < r.t.size(); ++j) {
      EXPECT_EQ(r.inputs[j][1].v, limit) << law_name(law) << " t = " << r.t[j];
      EXPECT_EQ(r.inputs[j][1].omega, 0.0);
      EXPECT_GE(r.commanded[j][1].v, 2.0);  // the law's command is not saturated
      EXPECT_NEAR(r.poses[j][1].x, limit * r.t[j], 1e-12);
      EXPECT_EQ(r.poses[j][1].y, 0.0);
      EXPECT_EQ(r.poses[j][1].theta, 0.0);
      EXPECT_EQ(r.inputs[j][0].v, 2.0);  // the leader is never saturated
    }
  }
}

/// The largest error over the outputs of the ramp case against its closed form (below).
double ramp_error(Law law, double tolerance) {
  Scenario s = with_drive(straight_line(law, "t", 3.0, 0.1), wheels(9.5));
  s.simulation.abs_tolerance = s.simulation.rel_tolerance = tolerance;
  const SimRecord r = record_simulation(s);
  const double vm = s.robots[0].drive->max_speed();
  double worst = 0.0;
  for (std::size_t j = 0; j < r.t.size(); ++j) {
    const double t = r.t[j];
    const double exact = t <= vm ? t * t / 2 : vm * t - vm * vm / 2;
    worst = std::max(worst, std::abs(r.poses[j][1].x - exact));
  }
  return worst;
}

// v0(t) = t. The robot starts on the leader and follows it exactly (zero error) until v0
// reaches v_max = 0.95 m/s at t = 0.95 s, inside the interval [0.9, 1.0): there the applied
// speed has a kink. After it the robot lags, its command grows and it stays saturated, so
//   x(t) = t²/2 for t ≤ v_max,   x(t) = v_max·t − v_max²/2 after.
TEST(DriveRun, TheSampledLoopStopsAtAKinkSoItIsExactThere) {
  // Either side of the kink the speed is a polynomial of degree ≤ 1, which Dormand–Prince
  // integrates exactly: what is left is rounding, whatever the tolerance.
  for (double tol : {1e-6, 1e-9, 1e-12}) EXPECT_LT(ramp_error(Law::sampled, tol), 1e-14) << tol;
}

TEST(DriveRun, TheContinuousLoopCrossesAKinkWithinAHundredTolerances) {
  // The continuous law's command depends on the state, so its kinks are not located: the
  // step across one is accepted on an error estimate that is too small there. Measured:
  // 47, 32 and 40 times the tolerance at 1e-8, 1e-10 and 1e-12 (docs/drive.md).
  for (double tol : {1e-8, 1e-10, 1e-12}) {
    const double e = ramp_error(Law::continuous, tol);
    EXPECT_LT(e, 100 * tol) << tol;
    EXPECT_GT(e, tol) << tol;  // the kink is felt: without it the case is exact
  }
}

TEST(DriveRun, KeepCurvatureKeepsTheCommandedCurvature) {
  Scenario s = with_drive(paper_scenario(Law::sampled), wheels(50, Saturation::keep_curvature));
  s.simulation.t_final_s = 5;
  const SimRecord r = record_simulation(s);
  int saturated = 0;
  for (std::size_t j = 0; j < r.t.size(); ++j)
    for (std::size_t i = 1; i < r.inputs[j].size(); ++i) {
      const Velocity& a = r.inputs[j][i];
      const Velocity& c = r.commanded[j][i];
      if (a.v == c.v && a.omega == c.omega) continue;
      ++saturated;
      EXPECT_NEAR(a.omega * c.v, c.omega * a.v, 1e-12 * std::abs(c.omega * c.v) + 1e-300);
      EXPECT_NEAR(requested_wheel_speed(*s.robots[i - 1].drive, a), 50.0, 1e-12);
    }
  EXPECT_GT(saturated, 0);  // the case does saturate
}

}  // namespace
}  // namespace cotrack
