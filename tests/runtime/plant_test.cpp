// The plant's pure parts: a base holding each command until the next; option parsing.

#include <gtest/gtest.h>

#include "cotrack/error.hpp"
#include "cotrack/model/arc.hpp"
#include "cotrack/runtime/plant.hpp"

namespace cotrack::runtime {
namespace {

TEST(SimulatedBase, HoldsEachCommandUntilTheNext) {
  SimulatedBase base({1, 2, 0.5}, 1'000'000'000);
  EXPECT_EQ(base.pose_at(5'000'000'000).x, 1.0);  // at rest until commanded
  base.command({1.0, 0.5}, 2'000'000'000);
  base.command({0.5, -1.0}, 3'000'000'000);
  const Pose expected = advance_along_arc(advance_along_arc({1, 2, 0.5}, {1.0, 0.5}, 1.0), {0.5, -1.0}, 0.25);
  const Pose p = base.pose_at(3'250'000'000);
  EXPECT_DOUBLE_EQ(p.x, expected.x);
  EXPECT_DOUBLE_EQ(p.y, expected.y);
  EXPECT_DOUBLE_EQ(p.theta, expected.theta);
  base.command({0, 0}, 2'500'000'000);  // a command stamped in the past applies from now on
  EXPECT_EQ(base.since_ns(), 3'000'000'000);
}

TEST(Plant, CmdVelTypes) {
  EXPECT_EQ(parse_cmd_vel_type("twist"), CmdVelType::twist);
  EXPECT_EQ(parse_cmd_vel_type("twist-stamped"), CmdVelType::twist_stamped);
  EXPECT_THROW(parse_cmd_vel_type("Twist"), InputError);
  EXPECT_STREQ(cmd_vel_type_name(CmdVelType::twist_stamped), "twist-stamped");
}

}  // namespace
}  // namespace cotrack::runtime
