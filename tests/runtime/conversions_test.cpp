// The runtime's pure parts: angles, quaternions, unwrapping, times, validation, names.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <limits>
#include <random>

#include "cotrack/error.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/domain.hpp"

namespace cotrack::runtime {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Angles, WrapIsInTheHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(3 * kPi), kPi);
  EXPECT_NEAR(wrap_angle(2 * kPi + 0.25), 0.25, 1e-15);
  EXPECT_NEAR(wrap_angle(-2 * kPi - 0.25), -0.25, 1e-15);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> any(-100.0, 100.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = any(rng), w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    const double turns = (a - w) / (2 * kPi);
    EXPECT_NEAR(turns, std::round(turns), 1e-12);
  }
}

TEST(Angles, QuaternionOfYawAndBack) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> any(-50.0, 50.0);
  for (int i = 0; i < 10000; ++i) {
    const double yaw = any(rng);
    const wire::Quaternion q = quaternion_from_yaw(yaw);
    EXPECT_EQ(q.x, 0.0);
    EXPECT_EQ(q.y, 0.0);
    EXPECT_NEAR(q.z * q.z + q.w * q.w, 1.0, 1e-15);
    const double back = *yaw_from_quaternion(q);
    EXPECT_GT(back, -kPi);
    EXPECT_LE(back, kPi);
    // Same direction (the distance on the circle), to a few ulps of |yaw| ≤ 50.
    EXPECT_NEAR(std::remainder(back - yaw, 2 * kPi), 0.0, 1e-13) << yaw;
  }
  // The half turn comes back as +π, never −π.
  EXPECT_DOUBLE_EQ(*yaw_from_quaternion({0, 0, 1, 0}), kPi);
  EXPECT_DOUBLE_EQ(*yaw_from_quaternion({0, 0, -1, 0}), kPi);
  EXPECT_DOUBLE_EQ(*yaw_from_quaternion({0, 0, 0, 1}), 0.0);
  EXPECT_DOUBLE_EQ(*yaw_from_quaternion({0, 0, 0, -1}), 0.0);
}

TEST(Angles, YawDoesNotDependOnTheQuaternionNorm) {
  const wire::Quaternion q = quaternion_from_yaw(2.0);
  const wire::Quaternion scaled{0, 0, 3 * q.z, 3 * q.w};
  EXPECT_NEAR(*yaw_from_quaternion(scaled), 2.0, 1e-15);
  EXPECT_FALSE(yaw_from_quaternion({0, 0, 0, 0}));
  EXPECT_FALSE(yaw_from_quaternion({0, 0, kNaN, 1}));
  // A rotation that tilts the x axis but keeps some heading still has a yaw: about x by 0.3,
  // then about z by 1.1 (q = q_z q_x).
  const double a = 0.15, b = 0.55;
  const wire::Quaternion qzx{std::cos(b) * std::sin(a), std::sin(b) * std::sin(a), std::sin(b) * std::cos(a),
                             std::cos(b) * std::cos(a)};
  EXPECT_NEAR(*yaw_from_quaternion(qzx), 1.1, 1e-15);
}

TEST(HeadingUnwrapper, FollowsSeveralTurnsBothWays) {
  HeadingUnwrapper u;
  // θ(t) = 1 + 7 sin(t): turns back and forth over more than two full circles.
  for (int i = 0; i <= 2000; ++i) {
    const double theta = 1.0 + 7.0 * std::sin(0.01 * i);
    EXPECT_NEAR(u.feed(wrap_angle(theta)), theta, 1e-13) << i;
  }
  EXPECT_NEAR(*u.heading(), 1.0 + 7.0 * std::sin(20.0), 1e-13);
}

TEST(HeadingUnwrapper, DoesNotDriftOverManyTurns) {
  HeadingUnwrapper u;
  double last = 0.0;
  for (int i = 0; i <= 1'000'000; ++i) last = u.feed(wrap_angle(0.003 * i));  // ~477 turns
  EXPECT_NEAR(last, 3000.0, 1e-11);
  EXPECT_EQ(u.turns(), 477);
}

TEST(HeadingUnwrapper, InitialBranchAsIsOrNearestTheReference) {
  // A robot that believes it heads 2π − 0.1 (real) reports yaw −0.1.
  HeadingUnwrapper as_is;
  EXPECT_DOUBLE_EQ(as_is.feed(-0.1), -0.1);
  HeadingUnwrapper nearest(2 * kPi);  // e.g. the leader's heading at start
  EXPECT_NEAR(nearest.feed(-0.1), 2 * kPi - 0.1, 1e-15);
  EXPECT_NEAR(nearest.feed(0.1), 2 * kPi + 0.1, 1e-15);  // and continues from there
  HeadingUnwrapper far(-20.0);
  EXPECT_NEAR(far.feed(0.5), 0.5 - 6 * kPi, 1e-14);  // −18.35, the branch nearest −20
  EXPECT_FALSE(HeadingUnwrapper().heading());
  far.reset();
  EXPECT_DOUBLE_EQ(far.feed(0.5), 0.5);
  EXPECT_NEAR(nearest_branch(0.5, -20.0), 0.5 - 6 * kPi, 1e-14);
  EXPECT_NEAR(nearest_branch(-3.0, 3.0), 2 * kPi - 3.0, 1e-15);
}

TEST(Time, NanosecondsAndSeconds) {
  EXPECT_EQ(nanoseconds_of({1, 500}), 1'000'000'500);
  const wire::Time neg = time_from_nanoseconds(-1);
  EXPECT_EQ(neg.sec, -1);
  EXPECT_EQ(neg.nanosec, 999'999'999u);
  EXPECT_EQ(nanoseconds_of(neg), -1);
  const wire::Time t = time_from_seconds(1.25);
  EXPECT_EQ(t.sec, 1);
  EXPECT_EQ(t.nanosec, 250'000'000u);
  EXPECT_EQ(time_from_seconds(-0.5).sec, -1);
  EXPECT_EQ(time_from_seconds(-0.5).nanosec, 500'000'000u);
  // 0.9999999999 s rounds to the next whole second, with the carry into sec.
  EXPECT_EQ(nanoseconds_of(time_from_seconds(0.9999999999)), 1'000'000'000);
  EXPECT_DOUBLE_EQ(seconds_of({3, 140'000'000}), 3.14);
  // k·T0 exactly as the simulator computes it, to the nanosecond.
  for (int k = 0; k < 100000; ++k) EXPECT_EQ(nanoseconds_from_seconds(k * 0.04), 40'000'000LL * k);
  EXPECT_THROW(time_from_nanoseconds(std::int64_t{1} << 62), std::out_of_range);
  EXPECT_THROW(nanoseconds_from_seconds(kNaN), std::out_of_range);
  const std::int64_t now = system_now_ns();
  EXPECT_GT(now, 1'600'000'000LL * 1'000'000'000LL);  // after 2020
  EXPECT_EQ(nanoseconds_of(time_from_nanoseconds(now)), now);
}

TEST(Validation, NonFiniteNumbersAndBadTimesAreInvalid) {
  wire::Odometry o = odometry_of({1, 2, 3}, {0.5, 0.1}, {1, 2}, "world", "robot1/base_link");
  EXPECT_TRUE(wire::is_valid(o));
  o.pose.pose.position.y = kNaN;
  EXPECT_FALSE(wire::is_valid(o));
  o = odometry_of({1, 2, 3}, {0.5, 0.1}, {1, 2}, "world", "b");
  o.twist.covariance[35] = kInf;
  EXPECT_FALSE(wire::is_valid(o));
  o = odometry_of({1, 2, 3}, {0.5, 0.1}, {1, 1'000'000'000u}, "world", "b");
  EXPECT_FALSE(wire::is_valid(o));

  wire::Twist t = twist_of({1, 2});
  EXPECT_TRUE(wire::is_valid(t));
  t.angular.z = -kInf;
  EXPECT_FALSE(wire::is_valid(t));
  wire::TwistStamped ts{{{0, 5}, ""}, twist_of({1, 2})};
  EXPECT_TRUE(wire::is_valid(ts));
  ts.twist.linear.z = kNaN;  // even a component the unicycle ignores
  EXPECT_FALSE(wire::is_valid(ts));

  wire::Broadcast b = broadcast_msg(3, 7, {1, 2, 100.0}, {4, 0});
  EXPECT_TRUE(wire::is_valid(b));
  b.theta = kNaN;
  EXPECT_FALSE(wire::is_valid(b));
  EXPECT_TRUE(wire::is_valid(wire::Clock{{5, 999'999'999u}}));
  EXPECT_FALSE(wire::is_valid(wire::Clock{{5, 1'000'000'000u}}));
}

TEST(Odometry, PlanarPoseAndVelocityBack) {
  const wire::Odometry o = odometry_of({1.5, -2.0, 7.0}, {0.3, -0.4}, {10, 20}, "world", "robot2/base_link");
  EXPECT_EQ(o.header.frame_id, "world");
  EXPECT_EQ(o.child_frame_id, "robot2/base_link");
  EXPECT_EQ(o.pose.pose.position.z, 0.0);
  EXPECT_EQ(o.twist.twist.linear.x, 0.3);
  EXPECT_EQ(o.twist.twist.angular.z, -0.4);
  const PlanarOdometry p = *planar_of(o);
  EXPECT_EQ(p.stamp_ns, 10'000'000'020);
  EXPECT_EQ(p.x, 1.5);
  EXPECT_EQ(p.y, -2.0);
  EXPECT_NEAR(p.yaw, 7.0 - 2 * kPi, 1e-15);
  EXPECT_EQ(p.velocity.v, 0.3);
  EXPECT_EQ(p.velocity.omega, -0.4);
  wire::Odometry bad = o;
  bad.pose.pose.orientation = {0, 0, 0, 0};
  EXPECT_FALSE(planar_of(bad));
  const wire::Broadcast b = broadcast_msg(2, 9, {1, 2, 30.0}, {1, 0});
  EXPECT_EQ(pose_of(b).theta, 30.0);  // real heading, never wrapped
}

TEST(Names, DomainIdFromTheCommandLineOrTheEnvironment) {
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(resolve_domain_id(""), 0u);
  EXPECT_EQ(resolve_domain_id("42"), 42u);
  EXPECT_EQ(resolve_domain_id("232"), 232u);
  ::setenv("ROS_DOMAIN_ID", "17", 1);
  EXPECT_EQ(resolve_domain_id(""), 17u);
  EXPECT_EQ(resolve_domain_id("3"), 3u);  // the command line wins
  ::setenv("ROS_DOMAIN_ID", "seven", 1);
  try {
    resolve_domain_id("");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "ROS_DOMAIN_ID");
    EXPECT_NE(std::string(e.what()).find("'seven'"), std::string::npos) << e.what();
  }
  ::unsetenv("ROS_DOMAIN_ID");
  for (const char* bad : {"233", "-1", "1.5", "x", "99999999999999999999"}) {
    try {
      resolve_domain_id(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, "--domain");
    }
  }
}

TEST(Names, TopicsFollowRos2) {
  const TopicNames n;
  EXPECT_EQ(n.cmd_vel(1), "rt/robot1/cmd_vel");
  EXPECT_EQ(n.odom(12), "rt/robot12/odom");
  EXPECT_EQ(n.broadcast(3), "rt/robot3/cotrack/broadcast");
  EXPECT_EQ(n.broadcast(0), "rt/leader/cotrack/broadcast");
  EXPECT_EQ(TopicNames::leader_odom(), "rt/leader/odom");
  EXPECT_EQ(TopicNames::clock(), "rt/clock");
  EXPECT_EQ(TopicNames::origin(), "rt/cotrack/origin");
  EXPECT_EQ(TopicNames("tb3_").cmd_vel(2), "rt/tb3_2/cmd_vel");
  for (const char* bad : {"", "3robot", "robot/", "a__b", "rob ot", "_x"}) EXPECT_THROW(TopicNames{bad}, InputError) << bad;
}

TEST(Names, RobotLists) {
  EXPECT_EQ(parse_robot_list("", 3), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(parse_robot_list("3,1", 4), (std::vector<int>{1, 3}));
  EXPECT_EQ(parse_robot_list("2-4,1,3", 5), (std::vector<int>{1, 2, 3, 4}));
  for (const char* bad : {"0", "6", "1,,2", "a", "3-1", "1-", "2,"}) EXPECT_THROW(parse_robot_list(bad, 5), InputError) << bad;
}

}  // namespace
}  // namespace cotrack::runtime
