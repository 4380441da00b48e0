// The differential-drive map (D1)-(D3) and its saturations, on cases whose answers are
// worked out by hand.

#include "cotrack/model/drive.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cotrack/random/splitmix.hpp"

namespace cotrack {
namespace {

// r = 0.1 m, L = 0.5 m, m = 10 rad/s: at most 1 m/s straight, 4 rad/s in place.
DriveSpec base(Saturation s = Saturation::clip) { return {0.1, 0.5, 10.0, s, ""}; }

TEST(WheelMap, ClosedForms) {
  // (v, ω) = (0.8, 2): ω_R = (1.6 + 1)/0.2 = 13, ω_L = (1.6 − 1)/0.2 = 3.
  const WheelSpeeds w = wheel_speeds(base(), {0.8, 2.0});
  EXPECT_DOUBLE_EQ(w.right, 13.0);
  EXPECT_DOUBLE_EQ(w.left, 3.0);
  // Turning in place: the wheels turn opposite ways, ±ωL/(2r).
  const WheelSpeeds spin = wheel_speeds(base(), {0.0, 4.0});
  EXPECT_DOUBLE_EQ(spin.right, 10.0);
  EXPECT_DOUBLE_EQ(spin.left, -10.0);
  // (D2) of those wheels.
  const Velocity back = body_velocity(base(), {13.0, 3.0});
  EXPECT_DOUBLE_EQ(back.v, 0.8);
  EXPECT_DOUBLE_EQ(back.omega, 2.0);
  EXPECT_DOUBLE_EQ(base().max_speed(), 1.0);
  EXPECT_DOUBLE_EQ(base().max_turn_rate(), 4.0);
}

TEST(WheelMap, InverseOfEachOtherAndRequestedIsTheFasterWheel) {
  SplitMix64 rng(3);
  const DriveSpec d{0.033, 0.16, 6.0, Saturation::clip, ""};
  for (int k = 0; k < 1000; ++k) {
    const Velocity c{rng.uniform() * 2 - 1, rng.uniform() * 8 - 4};
    const WheelSpeeds w = wheel_speeds(d, c);
    const Velocity b = body_velocity(d, w);
    EXPECT_NEAR(b.v, c.v, 1e-15);
    EXPECT_NEAR(b.omega, c.omega, 1e-14);
    const double faster = std::max(std::abs(w.right), std::abs(w.left));
    EXPECT_NEAR(requested_wheel_speed(d, c), faster, 1e-13 * faster);
  }
}

TEST(Saturation, WithinTheLimitTheCommandIsAppliedBitForBit) {
  for (Saturation s : {Saturation::clip, Saturation::keep_curvature}) {
    const Velocity c{0.7, -1.1};  // wheels 7 − 2.75 and 7 + 2.75 = 9.75 < 10
    const DriveResponse r = apply_drive(base(s), c);
    EXPECT_FALSE(r.saturated);
    EXPECT_EQ(r.applied.v, c.v);
    EXPECT_EQ(r.applied.omega, c.omega);
    EXPECT_DOUBLE_EQ(r.requested, 9.75);
  }
}

TEST(Saturation, ClipClipsEachWheelOnItsOwn) {
  // Wheels (13, 3): the right one is clipped to 10, the left one kept; the path bends less.
  const DriveResponse r = apply_drive(base(Saturation::clip), {0.8, 2.0});
  EXPECT_TRUE(r.saturated);
  EXPECT_DOUBLE_EQ(r.requested, 13.0);
  EXPECT_DOUBLE_EQ(r.applied.v, 0.1 * (10.0 + 3.0) / 2);      // 0.65
  EXPECT_DOUBLE_EQ(r.applied.omega, 0.1 * (10.0 - 3.0) / 0.5);  // 1.4
  EXPECT_NE(r.applied.omega / r.applied.v, 2.0 / 0.8);          // curvature changed
  // Straight on and too fast: both wheels at the limit, v = r·m exactly, no turn.
  const DriveResponse straight = apply_drive(base(Saturation::clip), {3.0, 0.0});
  EXPECT_EQ(straight.applied.v, base().max_speed());
  EXPECT_EQ(straight.applied.omega, 0.0);
  // Both wheels too fast in opposite directions: a turn in place at the limit.
  const DriveResponse spin = apply_drive(base(Saturation::clip), {0.0, -9.0});
  EXPECT_DOUBLE_EQ(spin.applied.omega, -base().max_turn_rate());
  EXPECT_EQ(spin.applied.v, 0.0);
}

TEST(Saturation, KeepCurvatureScalesBothWheelsByOneFactor) {
  const DriveResponse r = apply_drive(base(Saturation::keep_curvature), {0.8, 2.0});
  EXPECT_TRUE(r.saturated);
  // s = 10/13: the faster wheel lands on the limit, the slower one at 3·10/13.
  EXPECT_DOUBLE_EQ(r.applied.v, 0.8 * 10.0 / 13.0);
  EXPECT_DOUBLE_EQ(r.applied.omega, 2.0 * 10.0 / 13.0);
  EXPECT_DOUBLE_EQ(r.applied.omega / r.applied.v, 2.0 / 0.8);  // κ = ω/v kept
  const WheelSpeeds w = wheel_speeds(base(), r.applied);
  EXPECT_DOUBLE_EQ(w.right, 10.0);
  EXPECT_DOUBLE_EQ(w.left, 30.0 / 13.0);
  // Backwards and turning: the sign of both is kept too.
  const DriveResponse back = apply_drive(base(Saturation::keep_curvature), {-2.0, 3.0});
  EXPECT_LT(back.applied.v, 0.0);
  EXPECT_GT(back.applied.omega, 0.0);
  EXPECT_DOUBLE_EQ(back.applied.omega / back.applied.v, 3.0 / -2.0);
  EXPECT_DOUBLE_EQ(requested_wheel_speed(base(), back.applied), 10.0);
}

TEST(Saturation, BothRulesStayInsideTheDiamond) {
  SplitMix64 rng(11);
  for (Saturation s : {Saturation::clip, Saturation::keep_curvature})
    for (int k = 0; k < 1000; ++k) {
      const Velocity c{rng.uniform() * 6 - 3, rng.uniform() * 30 - 15};
      const DriveResponse r = apply_drive(base(s), c);
      EXPECT_LE(requested_wheel_speed(base(), r.applied), 10.0 * (1 + 1e-15));
      EXPECT_EQ(r.saturated, r.requested > 10.0);
    }
}

TEST(DrivePresets, TheirFigures) {
  const DriveSpec r = *drive_preset("robotarium");
  EXPECT_EQ(r.wheel_radius_m, 0.016);
  EXPECT_EQ(r.axle_length_m, 0.11);
  EXPECT_EQ(r.max_wheel_speed_rad_s, 12.5);
  EXPECT_DOUBLE_EQ(r.max_speed(), 0.2);
  const DriveSpec t = *drive_preset("turtlebot3-burger");
  EXPECT_DOUBLE_EQ(t.max_speed(), 0.22);  // ROBOTIS: maximum translational velocity 0.22 m/s
  EXPECT_NEAR(t.max_turn_rate(), 2.75, 1e-12);
  EXPECT_FALSE(drive_preset("turtlebot"));
  for (const std::string& name : drive_preset_names()) EXPECT_EQ(drive_preset(name)->preset, name);
}

}  // namespace
}  // namespace cotrack
