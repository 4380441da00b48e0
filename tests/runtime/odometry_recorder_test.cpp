// The launch's odometry track (runtime/odometry_recorder.hpp): messages in stamp order,
// headings unwrapped, read back at any time by linear interpolation, never extrapolated.

#include "cotrack/runtime/odometry_recorder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cotrack::runtime {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(OdometryTrack, ReadsTheMessageStampedTOrMixesTheTwoAroundIt) {
  OdometryTrack track;
  EXPECT_TRUE(track.add(0.0, 1.0, 2.0, 0.1, {1.0, 0.5}));
  EXPECT_TRUE(track.add(0.1, 2.0, 4.0, 0.3, {3.0, -0.5}));
  // Hand-computed: a quarter of the way from the first to the second, the first's twist.
  const auto q = track.at(0.025);
  ASSERT_TRUE(q.has_value());
  EXPECT_DOUBLE_EQ(q->pose.x, 1.25);
  EXPECT_DOUBLE_EQ(q->pose.y, 2.5);
  EXPECT_DOUBLE_EQ(q->pose.theta, 0.15);
  EXPECT_EQ(q->u.v, 1.0);
  EXPECT_EQ(q->u.omega, 0.5);
  // Within 1 µs of a stamp: that message as it is.
  const auto exact = track.at(0.1 + 5e-7);
  ASSERT_TRUE(exact.has_value());
  EXPECT_EQ(exact->t, 0.1);
  EXPECT_EQ(exact->pose.x, 2.0);
  EXPECT_EQ(exact->u.v, 3.0);
  // Nothing outside the span.
  EXPECT_FALSE(track.at(-0.01).has_value());
  EXPECT_FALSE(track.at(0.2).has_value());
  EXPECT_FALSE(OdometryTrack{}.at(0.0).has_value());
}

TEST(OdometryTrack, DropsMessagesBeforeTheOriginOrNotNewerThanTheLast) {
  OdometryTrack track;
  EXPECT_FALSE(track.add(-0.01, 0, 0, 0, {}));
  EXPECT_TRUE(track.add(0.0, 0, 0, 0, {}));
  EXPECT_TRUE(track.add(0.02, 1, 0, 0, {}));
  EXPECT_FALSE(track.add(0.02, 5, 0, 0, {}));  // a repeat
  EXPECT_FALSE(track.add(0.01, 5, 0, 0, {}));  // late
  EXPECT_EQ(track.heard().size(), 2u);
  EXPECT_EQ(track.heard().back().pose.x, 1.0);
}

TEST(OdometryTrack, UnwrapsTheHeadingAcrossPi) {
  OdometryTrack track;
  track.add(0.0, 0, 0, kPi - 0.1, {});
  track.add(0.1, 0, 0, -kPi + 0.1, {});  // turned on by 0.2 rad, not back by 2π − 0.2
  EXPECT_NEAR(track.heard().back().pose.theta, kPi + 0.1, 1e-12);
  EXPECT_NEAR(track.at(0.05)->pose.theta, kPi, 1e-12);
}

}  // namespace
}  // namespace cotrack::runtime
