// Minimum distance, close approaches and time outside the arena (analysis/bodies.hpp) on
// constructed motions with closed forms, sampled on a grid that does not hit the answers.

#include "cotrack/analysis/bodies.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace cotrack {
namespace {

/// Feeds `poses_at(t)` (leader first) at t = 0, Δ, 2Δ, … and at t_end.
template <typename F>
BodiesSummary measure(const BodiesSpec& spec, int n, double dt, double t_end, F poses_at) {
  BodyMetrics m(spec, n);
  for (int j = 0;; ++j) {
    const double t = std::min(j * dt, t_end);
    const std::vector<Pose> p = poses_at(t);
    m.add(t, p);
    if (t >= t_end) break;
  }
  return m.summary();
}

// Robot 1 at (−1 + t, 0), robot 2 at (0.5, −1 + t): d(t)² = (1.5 − t)² + (t − 1)², smallest at
// t = 1.25, d = √0.125. Robot 3 far away. With ρ = 0.25 the discs overlap while d² < 0.25,
// i.e. 2t² − 5t + 3 < 0: for t in (1, 1.5) exactly.
std::vector<Pose> crossing(double t) {
  return {{0, 0, 0}, {-1 + t, 0, 0}, {0.5, -1 + t, 0}, {10, 10, 0}};
}

TEST(Bodies, MinimumDistanceOfTwoStraightLinesIsTheClosedForm) {
  const BodiesSummary b = measure(BodiesSpec{}, 3, 0.3, 3.0, crossing);
  ASSERT_TRUE(b.min_distance_m);
  EXPECT_NEAR(*b.min_distance_m, std::sqrt(0.125), 1e-15);
  EXPECT_NEAR(b.min_distance_at_s, 1.25, 1e-14);  // between the samples 1.2 and 1.5
  EXPECT_EQ(b.min_pair_i, 1);
  EXPECT_EQ(b.min_pair_j, 2);
  EXPECT_TRUE(b.approaches.empty());  // no safety radius, no approaches
  EXPECT_TRUE(b.time_outside_s.empty());
}

TEST(Bodies, ACloseApproachStartsAndEndsWhereTheDiscsTouch) {
  BodiesSpec spec;
  spec.safety_radius_m = 0.25;
  const BodiesSummary b = measure(spec, 3, 0.3, 3.0, crossing);
  ASSERT_EQ(b.approaches.size(), 1u);
  const CloseApproach& c = b.approaches[0];
  EXPECT_EQ(c.i, 1);
  EXPECT_EQ(c.j, 2);
  EXPECT_NEAR(c.from_s, 1.0, 1e-14);
  ASSERT_TRUE(c.to_s);
  EXPECT_NEAR(*c.to_s, 1.5, 1e-14);
  EXPECT_NEAR(c.min_distance_m, std::sqrt(0.125), 1e-15);
  // A smaller body: the discs never overlap (2ρ = 0.3 < √0.125 ≈ 0.354).
  spec.safety_radius_m = 0.15;
  EXPECT_TRUE(measure(spec, 3, 0.3, 3.0, crossing).approaches.empty());
}

TEST(Bodies, ApproachesAreCountedEachTimeAndOneStillOpenHasNoEnd) {
  // Robot 2 oscillates towards robot 1: d(t) = 1 − 0.8 sin²(πt/2)... sampled finely; with
  // 2ρ = 0.5 the distance is below it around t = 1, 3, 5 (d(odd) = 0.2), the last still open at 5.
  BodiesSpec spec;
  spec.safety_radius_m = 0.25;
  const auto poses = [](double t) {
    const double s = std::sin(3.141592653589793 * t / 2);
    return std::vector<Pose>{{0, 0, 0}, {0, 0, 0}, {1 - 0.8 * s * s, 0, 0}};
  };
  const BodiesSummary b = measure(spec, 2, 0.01, 5.0, poses);
  ASSERT_EQ(b.approaches.size(), 3u);
  // d < 0.5 ⇔ sin²(πt/2) > 5/8: starts at t = (2/π)·asin(√(5/8)) ≈ 0.5837 (to the grid's
  // interpolation error, O(Δt²)).
  const double start = 2 / 3.141592653589793 * std::asin(std::sqrt(5.0 / 8));
  EXPECT_NEAR(b.approaches[0].from_s, start, 1e-4);
  EXPECT_NEAR(*b.approaches[0].to_s, 2 - start, 1e-4);
  EXPECT_NEAR(b.approaches[1].from_s, 2 + start, 1e-4);
  EXPECT_FALSE(b.approaches[2].to_s);  // d(5) = 0.2: still close at the end
  EXPECT_NEAR(b.approaches[2].min_distance_m, 0.2, 1e-12);
  EXPECT_NEAR(*b.min_distance_m, 0.2, 1e-12);
}

TEST(Bodies, TimeOutsideTheArenaIsTheClosedForm) {
  // Arena [0, 2] × [0, 1]. Robot 1 along y = 0.5 from x = −1 to 3 at 1 m/s: outside for
  // t < 1 and t > 3, 2 s of 4. Robot 2 at x = 1 rising from y = 0.5 at 0.25 m/s: leaves
  // through y = 1 at t = 2, outside 2 s. Robot 3 stays inside. Robot 4 is never inside.
  BodiesSpec spec;
  spec.arena = ArenaSpec{0, 2, 0, 1};
  const auto poses = [](double t) {
    return std::vector<Pose>{{0, 0, 0}, {-1 + t, 0.5, 0}, {1, 0.5 + 0.25 * t, 0}, {1, 0.5, 0}, {5, -3 + 0.1 * t, 0}};
  };
  const BodiesSummary b = measure(spec, 4, 0.3, 4.0, poses);
  ASSERT_EQ(b.time_outside_s.size(), 4u);
  EXPECT_NEAR(b.time_outside_s[0], 2.0, 1e-14);
  EXPECT_NEAR(b.time_outside_s[1], 2.0, 1e-14);
  EXPECT_EQ(b.time_outside_s[2], 0.0);
  EXPECT_NEAR(b.time_outside_s[3], 4.0, 1e-14);
}

}  // namespace
}  // namespace cotrack
