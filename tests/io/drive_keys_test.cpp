// The keys of the robots as they really are: `drive` (fleet default), `robots[k].drive`
// (per robot), `safety` and `arena`. What loads, and bad values as InputErrors naming file,
// line and key. Base text test::kValid (19 lines, robots 1 and 2 on lines 7 and 8; appended
// keys start at line 20).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cotrack/io/scenario_file.hpp"
#include "io/scenario_test_support.hpp"

namespace cotrack {
namespace {

using test::edit;
using test::fails_at;
using test::kValid;
using test::load;


TEST(DriveKeys, NoneByDefault) {
  const Scenario s = load(kValid);
  EXPECT_FALSE(s.any_drive());
  EXPECT_FALSE(s.bodies.any());
}

TEST(DriveKeys, APresetIsEveryRobotsBase) {
  const Scenario s = load(kValid + "drive: turtlebot3-burger\n");
  ASSERT_TRUE(s.robots[0].drive && s.robots[1].drive);
  for (const RobotSpec& r : s.robots) {
    EXPECT_EQ(r.drive->preset, "turtlebot3-burger");
    EXPECT_EQ(r.drive->wheel_radius_m, 0.033);
    EXPECT_EQ(r.drive->axle_length_m, 0.160);
    EXPECT_EQ(r.drive->max_wheel_speed_rad_s, 0.22 / 0.033);
    EXPECT_EQ(r.drive->saturation, Saturation::clip);
  }
}

TEST(DriveKeys, AMapWithItsSaturation) {
  const Scenario s =
      load(kValid + "drive: {wheel_radius: 0.05, axle_length: 0.3, max_wheel_speed: 2*pi, saturation: keep-curvature}\n");
  const DriveSpec& d = *s.robots[1].drive;
  EXPECT_EQ(d.wheel_radius_m, 0.05);
  EXPECT_EQ(d.axle_length_m, 0.3);
  EXPECT_EQ(d.max_wheel_speed_rad_s, 2 * 3.141592653589793);
  EXPECT_EQ(d.saturation, Saturation::keep_curvature);
  EXPECT_TRUE(d.preset.empty());
  // The default saturation is clip.
  EXPECT_EQ(load(kValid + "drive: {wheel_radius: 0.05, axle_length: 0.3, max_wheel_speed: 6}\n")
                .robots[0]
                .drive->saturation,
            Saturation::clip);
}

TEST(DriveKeys, APerRobotDriveOverridesTheFleetDefault) {
  const std::string yaml =
      edit(kValid, "{id: 2, pose: [0, 1, 0], offset: [0, 1]}", "{id: 2, pose: [0, 1, 0], offset: [0, 1], drive: robotarium}") +
      "drive: turtlebot3-burger\n";
  const Scenario s = load(yaml);
  EXPECT_EQ(s.robots[0].drive->preset, "turtlebot3-burger");
  EXPECT_EQ(s.robots[1].drive->preset, "robotarium");
  EXPECT_EQ(s.robots[1].drive->wheel_radius_m, 0.016);
  // Without a fleet default, only that robot has a base.
  const Scenario only = load(edit(kValid, "{id: 1, pose: [1, 0, 0]}", "{id: 1, pose: [1, 0, 0], drive: robotarium}"));
  EXPECT_TRUE(only.robots[0].drive);
  EXPECT_FALSE(only.robots[1].drive);
}

TEST(DriveKeys, SetByOverride) {
  const Scenario s = load(kValid, {"drive=robotarium", "robots[1].drive.wheel_radius=0.02",
                                   "robots[1].drive.axle_length=0.1", "robots[1].drive.max_wheel_speed=10"});
  EXPECT_EQ(s.robots[0].drive->preset, "robotarium");
  EXPECT_EQ(s.robots[1].drive->wheel_radius_m, 0.02);
  EXPECT_EQ(s.robots[1].drive->max_wheel_speed_rad_s, 10);
}

TEST(BodiesKeys, SafetyAndArena) {
  const Scenario s = load(kValid + "safety: {radius: 0.1}\narena: {x: [-2, 3], y: [-1, 4]}\n");
  ASSERT_TRUE(s.bodies.safety_radius_m && s.bodies.arena);
  EXPECT_EQ(*s.bodies.safety_radius_m, 0.1);
  EXPECT_EQ(s.bodies.arena->x_min, -2);
  EXPECT_EQ(s.bodies.arena->x_max, 3);
  EXPECT_EQ(s.bodies.arena->y_min, -1);
  EXPECT_EQ(s.bodies.arena->y_max, 4);
  EXPECT_FALSE(load(kValid + "safety:\narena:\n").bodies.any());  // written empty: off
}

// ---- bad values -----------------------------------------------------------------------------

TEST(DriveErrors, UnknownPresetSuggestsOne) {
  EXPECT_TRUE(fails_at(kValid + "drive: robotarum\n", 20, "drive",
                       "unknown drive preset 'robotarum' (did you mean 'robotarium'?)"));
}

TEST(DriveErrors, NegativeWheelRadius) {
  EXPECT_TRUE(fails_at(kValid + "drive:\n  wheel_radius: -0.03\n  axle_length: 0.16\n  max_wheel_speed: 6\n", 21,
                       "drive.wheel_radius", "expected a wheel radius (m) > 0, got -0.03"));
}

TEST(DriveErrors, ZeroAxleAndZeroLimit) {
  EXPECT_TRUE(fails_at(kValid + "drive:\n  wheel_radius: 0.03\n  axle_length: 0\n  max_wheel_speed: 6\n", 22,
                       "drive.axle_length", "> 0, got 0"));
  EXPECT_TRUE(fails_at(kValid + "drive:\n  wheel_radius: 0.03\n  axle_length: 0.1\n  max_wheel_speed: 0\n", 23,
                       "drive.max_wheel_speed", "expected a wheel speed limit (rad/s) > 0, got 0"));
}

TEST(DriveErrors, MissingKey) {
  EXPECT_TRUE(fails_at(kValid + "drive:\n  wheel_radius: 0.03\n  axle_length: 0.1\n", 21, "drive.max_wheel_speed",
                       "missing required key 'max_wheel_speed'"));
}

TEST(DriveErrors, UnknownSaturation) {
  EXPECT_TRUE(fails_at(kValid + "drive:\n  wheel_radius: 0.03\n  axle_length: 0.1\n  max_wheel_speed: 6\n"
                                "  saturation: keep-curvatur\n",
                       24, "drive.saturation", "did you mean 'keep-curvature'?"));
}

TEST(DriveErrors, UnknownKeyAndWrongShape) {
  EXPECT_TRUE(fails_at(kValid + "drive:\n  wheel_radius: 0.03\n  axel_length: 0.1\n", 22, "drive.axel_length",
                       "did you mean 'axle_length'?"));
  EXPECT_TRUE(fails_at(kValid + "drive: [1, 2]\n", 20, "drive", "got a list of 2 items"));
  EXPECT_TRUE(fails_at(kValid + "drive:\n", 20, "drive", "got nothing (null)"));
}

TEST(DriveErrors, PerRobotDriveNamesTheRobot) {
  EXPECT_TRUE(fails_at(edit(kValid, "{id: 2, pose: [0, 1, 0], offset: [0, 1]}",
                            "{id: 2, pose: [0, 1, 0], offset: [0, 1], drive: {wheel_radius: 0.1, axle_length: -1, "
                            "max_wheel_speed: 3}}"),
                       8, "robots[1].drive.axle_length", "expected an axle length (m) > 0, got -1"));
}

TEST(BodiesErrors, SafetyRadius) {
  EXPECT_TRUE(fails_at(kValid + "safety:\n  radius: 0\n", 21, "safety.radius", "expected a body radius (m) > 0, got 0"));
  EXPECT_TRUE(fails_at(kValid + "safety:\n  diameter: 0.2\n", 21, "safety.diameter", "unknown key 'diameter'"));
  EXPECT_TRUE(fails_at(kValid + "safety: {}\n", 20, "safety.radius", "missing required key 'radius'"));
}

TEST(BodiesErrors, ArenaRanges) {
  EXPECT_TRUE(fails_at(kValid + "arena:\n  x: [2, 1]\n  y: [0, 1]\n", 21, "arena.x", "expected x_min < x_max, got [2, 1]"));
  EXPECT_TRUE(fails_at(kValid + "arena:\n  x: [0, 1]\n  y: [0, 0]\n", 22, "arena.y", "expected y_min < y_max, got [0, 0]"));
  EXPECT_TRUE(fails_at(kValid + "arena:\n  x: [0, 1, 2]\n  y: [0, 1]\n", 21, "arena.x",
                       "expected a list of 2 numbers [x_min, x_max], got a list of 3 items"));
  EXPECT_TRUE(fails_at(kValid + "arena:\n  x: [0, 1]\n", 21, "arena.y", "missing required key 'y'"));
}

}  // namespace
}  // namespace cotrack
