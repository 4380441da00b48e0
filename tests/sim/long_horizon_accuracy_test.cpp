// The paper scenario at t = 10⁴ s against the independent long-double reference
// (sim/reference_solution.hpp: the closed loop re-written from the paper's formulas, RKF78
// at 1e-16 in long double), for the general simulator and the fleet engine.
//
// What limits the accuracy there (docs/reliability.md, "Long horizons"): the unwrapped
// heading. θ0(10⁴ s) ≈ 7990 rad, whose ulp is 9.1e-13, and every step adds h·ω to it, so the
// heading's rounding walks off by a few 1e-10 rad by 10⁴ s; the position inherits it through
// the leader's circle (radius v0/ω0 ≈ 5 m). The followers track the leader to rounding, so
// every node carries the same error — the law adds nothing of its own, which this test checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "sim/reference_solution.hpp"
#include "support/child_process.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack {
namespace {

constexpr double kHorizon_s = 1e4;

struct PoseErrors {
  double position_m = 0.0;  // max over nodes of max(|Δx|, |Δy|)
  double heading_rad = 0.0;
  double spread_m = 0.0;    // how much the nodes' position errors differ from the leader's
};

PoseErrors errors_of(const std::vector<Pose>& got, const std::vector<Pose>& ref) {
  PoseErrors e;
  const double lx = got[0].x - ref[0].x, ly = got[0].y - ref[0].y;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const double dx = got[i].x - ref[i].x, dy = got[i].y - ref[i].y;
    e.position_m = std::max({e.position_m, std::abs(dx), std::abs(dy)});
    e.heading_rad = std::max(e.heading_rad, std::abs(got[i].theta - ref[i].theta));
    e.spread_m = std::max({e.spread_m, std::abs(dx - lx), std::abs(dy - ly)});
  }
  return e;
}

TEST(LongHorizon, PoseErrorAgainstTheLongDoubleReferenceAt1e4sIsTheHeadingsRounding) {
  if (testing::kSanitized) GTEST_SKIP() << "the long-double reference to 1e4 s takes minutes under ASan";
  Scenario s = testing::paper_scenario(Law::sampled);
  s.simulation.t_final_s = kHorizon_s;
  const std::vector<Pose> ref = testing::reference_poses_at(s, static_cast<testing::Real>(kHorizon_s));

  const PoseErrors general = errors_of(simulate_poses_at(s, kHorizon_s), ref);
  FleetEngine fleet = FleetEngine::from_scenario(s);
  fleet.run();
  ASSERT_FALSE(fleet.diverged());
  ASSERT_DOUBLE_EQ(fleet.time(), kHorizon_s);
  std::vector<Pose> fleet_poses;
  for (int i = 0; i <= fleet.num_robots(); ++i) fleet_poses.push_back(fleet.world_pose(i));
  const PoseErrors engine = errors_of(fleet_poses, ref);
  std::printf("t = 1e4 s vs long-double reference: general %.3e m, %.3e rad; fleet %.3e m, %.3e rad\n",
              general.position_m, general.heading_rad, engine.position_m, engine.heading_rad);

  for (const PoseErrors& e : {general, engine}) {
    // The heading: a rounding walk of about 1e-9 rad at most by 10⁴ s (measured: 6.3e-10
    // general, 2.7e-10 fleet); the position: that heading error on a ~5 m circle.
    EXPECT_LT(e.heading_rad, 1e-9);
    EXPECT_LT(e.position_m, 5.0 * 1e-9);
    // The followers carry the leader's error and nothing of their own.
    EXPECT_LT(e.spread_m, 1e-11);
  }
}

}  // namespace
}  // namespace cotrack
