// The robots' ROS 2 bindings (runtime/ros_bindings.hpp): resolution and precedence, the errors
// that name the key, ROS 2's name resolution and remapping, the odometry origin's closed form,
// the frame check, and the plant's cmd_vel timeout.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cotrack/error.hpp"
#include "cotrack/io/ros_names.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/plant.hpp"
#include "cotrack/runtime/ros_bindings.hpp"

namespace cotrack::runtime {
namespace {

/// A two-robot scenario with `ros_keys` spliced into runtime (fleet) and robots (per robot).
std::string fleet_yaml(const std::string& fleet, const std::string& robot1, const std::string& robot2) {
  return "name: bindings\n"
         "leader: {pose: [0, 0, 0], v: 1, omega: 0}\n"
         "robots:\n"
         "  - id: 1\n"
         "    pose: [-0.33, -0.4, -pi/6]\n" +
         (robot1.empty() ? "" : "    ros: " + robot1 + "\n") +
         "  - id: 2\n"
         "    pose: [1, 2, 3]\n" +
         (robot2.empty() ? "" : "    ros: " + robot2 + "\n") +
         "graph: {edges: [[0, 1], [1, 2]]}\n"
         "controller: {law: sampled, kv: 1, komega: 1, period: 0.04}\n"
         "simulation: {t_final: 1}\n" +
         (fleet.empty() ? "" : "runtime:\n  ros: " + fleet + "\n");
}

Scenario load(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  return load_scenario_text(yaml, "fleet.yaml", sets);
}

/// The InputError's "file:line: key: message".
std::string error_of(const std::string& yaml, const RosDefaults& d = {}) {
  try {
    resolve_ros_bindings(load(yaml), d);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RosBindings, DefaultsAreRep105UnderTheRobotPrefix) {
  const RosBindings b = resolve_ros_bindings(load(fleet_yaml("", "", "")), {});
  ASSERT_EQ(b.robots.size(), 2u);
  const RosBinding& r = b.robot(2);
  EXPECT_EQ(r.ros_namespace, "/robot2");
  EXPECT_EQ(r.cmd_vel_topic, "/robot2/cmd_vel");
  EXPECT_EQ(r.cmd_vel_dds(), "rt/robot2/cmd_vel");
  EXPECT_EQ(r.cmd_vel_type, CmdVelType::twist);
  EXPECT_EQ(r.pose_source, PoseSource::odom);
  EXPECT_EQ(r.pose_dds(), "rt/robot2/odom");
  EXPECT_EQ(r.pose_frame, "robot2/odom");
  EXPECT_EQ(r.base_frame, "robot2/base_link");
  EXPECT_FALSE(r.odom_origin);
  EXPECT_EQ(b.distro, RosDistro::jazzy);
  // Without bindings in the file the topics are those of the prefix alone, as before them.
  const TopicNames plain("robot"), bound = b.topics();
  for (int i : {1, 2}) {
    EXPECT_EQ(bound.cmd_vel(i), plain.cmd_vel(i));
    EXPECT_EQ(bound.odom(i), plain.odom(i));
    EXPECT_EQ(bound.broadcast(i), plain.broadcast(i));
    EXPECT_EQ(bound.ros_namespace(i), plain.ros_namespace(i));
  }
}

TEST(RosBindings, TheRobotsOwnKeyWinsOverTheFilesWhichWinsOverTheCommandLine) {
  const std::string yaml = fleet_yaml(
      "{distro: humble, cmd_vel: {type: twist-stamped, topic: diff_drive_controller/cmd_vel}, base_frame: base_footprint}",
      "{namespace: tb3_0, cmd_vel: {type: twist}, base_frame: tb3_0/base_footprint, odom_origin: [1, -2, -pi/6]}",
      "{pose: {source: pose, topic: /vrpn_mocap/robot2/pose}, cmd_vel: {topic: /robot2/cmd_vel}}");
  const RosBindings b = resolve_ros_bindings(load(yaml), {"tb3_", CmdVelType::twist, RosDistro::jazzy});
  EXPECT_EQ(b.distro, RosDistro::humble);  // the file's, over --ros-distro
  const RosBinding& one = b.robot(1);
  EXPECT_EQ(one.ros_namespace, "/tb3_0");  // its own, over --robot-prefix
  EXPECT_EQ(one.cmd_vel_type, CmdVelType::twist);  // its own, over the file's twist-stamped
  EXPECT_EQ(one.cmd_vel_topic, "/tb3_0/diff_drive_controller/cmd_vel");  // the file's, under its namespace
  EXPECT_EQ(one.pose_topic, "/tb3_0/odom");
  EXPECT_EQ(one.pose_frame, "tb3_0/odom");
  EXPECT_EQ(one.base_frame, "tb3_0/base_footprint");
  ASSERT_TRUE(one.odom_origin);
  EXPECT_EQ(one.odom_origin->y, -2.0);
  EXPECT_DOUBLE_EQ(one.odom_origin->theta, -M_PI / 6);  // an expression, as every angle
  const RosBinding& two = b.robot(2);
  EXPECT_EQ(two.ros_namespace, "/tb3_2");  // --robot-prefix: nothing in the file names it
  EXPECT_EQ(two.cmd_vel_type, CmdVelType::twist_stamped);  // the file's, over --cmd-vel twist
  EXPECT_EQ(two.cmd_vel_dds(), "rt/robot2/cmd_vel");       // absolute
  EXPECT_EQ(two.pose_source, PoseSource::pose);
  EXPECT_EQ(two.pose_dds(), "rt/vrpn_mocap/robot2/pose");
  EXPECT_EQ(two.pose_frame, "world");  // motion capture is in the world frame
  EXPECT_EQ(two.base_frame, "base_footprint");  // the file's
  // The fleet's topics follow: robot 1's broadcasts are under its namespace.
  EXPECT_EQ(b.topics().broadcast(1), "rt/tb3_0/cotrack/broadcast");
  EXPECT_EQ(b.topics().cmd_vel(1), "rt/tb3_0/diff_drive_controller/cmd_vel");
  // With nothing in the file, the command line's --cmd-vel is the default.
  EXPECT_EQ(resolve_ros_bindings(load(fleet_yaml("", "", "")), {"robot", CmdVelType::twist_stamped}).robot(1).cmd_vel_type,
            CmdVelType::twist_stamped);
}

TEST(RosBindings, SetReachesEveryKey) {
  const Scenario s = load(fleet_yaml("", "", ""), {"robots[1].ros.namespace=tb3_7", "runtime.ros.cmd_vel.type=twist-stamped",
                                                   "robots[0].ros.pose.source=world", "runtime.ros.distro=humble",
                                                   "robots[1].ros.odom_origin=[1, 2, pi/2]"});
  const RosBindings b = resolve_ros_bindings(s, {});
  EXPECT_EQ(b.robot(2).ros_namespace, "/tb3_7");
  EXPECT_EQ(b.robot(1).cmd_vel_type, CmdVelType::twist_stamped);
  EXPECT_EQ(b.robot(1).pose_source, PoseSource::world);
  EXPECT_EQ(b.robot(1).pose_frame, "world");
  EXPECT_EQ(b.distro, RosDistro::humble);
  ASSERT_TRUE(b.robot(2).odom_origin);
  EXPECT_DOUBLE_EQ(b.robot(2).odom_origin->theta, M_PI / 2);
}

TEST(RosBindings, ErrorsNameFileLineAndKey) {
  // The reader's: a value wrong in itself.
  auto read_error = [](const std::string& yaml) {
    try {
      load(yaml);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(read_error(fleet_yaml("", "{pose: {source: gps}}", "")).find("fleet.yaml:6: robots[0].ros.pose.source: unknown pose source"),
            std::string::npos)
      << read_error(fleet_yaml("", "{pose: {source: gps}}", ""));
  EXPECT_NE(read_error(fleet_yaml("{cmd_vel: {type: twiststamped}}", "", "")).find("runtime.ros.cmd_vel.type: unknown cmd_vel type"),
            std::string::npos);
  EXPECT_NE(read_error(fleet_yaml("{cmd_vel: {type: twiststamped}}", "", "")).find("did you mean 'twist-stamped'"),
            std::string::npos);
  EXPECT_NE(read_error(fleet_yaml("", "", "{cmd_vel: {topic: cmd vel}}")).find("fleet.yaml:8: robots[1].ros.cmd_vel.topic"),
            std::string::npos)
      << read_error(fleet_yaml("", "", "{cmd_vel: {topic: cmd vel}}"));
  EXPECT_NE(read_error(fleet_yaml("", "{namespace: 3robot}", "")).find("starts with a digit"), std::string::npos);
  EXPECT_NE(read_error(fleet_yaml("{distro: iron}", "", "")).find("runtime.ros.distro"), std::string::npos);
  EXPECT_NE(read_error(fleet_yaml("{namespace: x}", "", "")).find("runtime.ros.namespace: unknown key 'namespace'"), std::string::npos)
      << read_error(fleet_yaml("{namespace: x}", "", ""));
  // The resolution's: what only the whole fleet shows, at the key that makes it.
  EXPECT_NE(error_of(fleet_yaml("", "{namespace: tb3_0}", "{namespace: /tb3_0}")).find("fleet.yaml:9: robots[1].ros.namespace: "
                                                                                       "robot 2's namespace '/tb3_0' is also robot 1's"),
            std::string::npos)
      << error_of(fleet_yaml("", "{namespace: tb3_0}", "{namespace: /tb3_0}"));
  EXPECT_NE(error_of(fleet_yaml("{cmd_vel: {topic: /cmd_vel}}", "", "")).find("runtime.ros.cmd_vel.topic: robot 2's topic "
                                                                              "'/cmd_vel' is also robot 1's"),
            std::string::npos)
      << error_of(fleet_yaml("{cmd_vel: {topic: /cmd_vel}}", "", ""));
  EXPECT_NE(error_of(fleet_yaml("", "{pose: {frame: odom}}", "{pose: {frame: odom}}")).find("odometry frame 'odom'"),
            std::string::npos);
  EXPECT_NE(error_of(fleet_yaml("", "{pose: {source: world}, odom_origin: [0, 0, 0]}", "")).find("robots[0].ros.odom_origin"),
            std::string::npos);
  EXPECT_NE(error_of(fleet_yaml("", "{namespace: /}", "")).find("robots[0].ros.namespace"), std::string::npos);
  EXPECT_NE(error_of(fleet_yaml("", "", ""), {"3x"}).find("--robot-prefix"), std::string::npos);
}

TEST(RosNames, Rcl) {
  for (const char* ok : {"cmd_vel", "/vrpn_mocap/robot1/pose", "diff_drive_controller/cmd_vel", "~/x", "a1_b"})
    EXPECT_EQ(ros_topic_problem(ok), "") << ok;
  for (const char* bad : {"", "cmd vel", "/", "a//b", "a/", "1a", "a__b", "~x", "a-b"})
    EXPECT_NE(ros_topic_problem(bad), "") << bad;
  EXPECT_EQ(ros_namespace_problem("/"), "");
  EXPECT_NE(ros_namespace_problem("~/x"), "");
  EXPECT_EQ(tf_frame_problem("tb3_0/base_footprint"), "");
  EXPECT_NE(tf_frame_problem("/odom"), "");
  EXPECT_NE(tf_frame_problem("my odom"), "");
}

TEST(RosBindings, NamesResolveAsRclExpandsThem) {
  EXPECT_EQ(resolve_ros_name("cmd_vel", "/tb3_0", "cotrack_node"), "/tb3_0/cmd_vel");
  EXPECT_EQ(resolve_ros_name("/cmd_vel", "/tb3_0", "cotrack_node"), "/cmd_vel");
  EXPECT_EQ(resolve_ros_name("~/state", "/tb3_0", "cotrack_node"), "/tb3_0/cotrack_node/state");
  EXPECT_EQ(resolve_ros_name("~", "/tb3_0", "cotrack_node"), "/tb3_0/cotrack_node");
  EXPECT_EQ(resolve_ros_name("cmd_vel", "/", "cotrack_node"), "/cmd_vel");
}

TEST(RosBindings, RemappingAsRos2Does) {
  RosBindings b = resolve_ros_bindings(load(fleet_yaml("", "", "")), {});
  // FROM as the node names it, relative or absolute; TO resolved alike.
  const auto lines = apply_remaps(
      b, {1}, parse_ros_args({"-r", "cmd_vel:=diff_drive_controller/cmd_vel", "--remap", "/robot1/odom:=/mocap/odom",
                              "-r", "scan:=/scan"}));
  EXPECT_EQ(b.robot(1).cmd_vel_topic, "/robot1/diff_drive_controller/cmd_vel");
  EXPECT_EQ(b.robot(1).pose_topic, "/mocap/odom");
  EXPECT_EQ(b.robot(2).cmd_vel_topic, "/robot2/cmd_vel");  // another node's robot: untouched
  ASSERT_EQ(lines.size(), 1u);  // scan:= matched nothing: said, not an error (rcl ignores it)
  EXPECT_NE(lines[0].find("scan:=/scan"), std::string::npos);
  // __ns moves the relative names; an absolute one stays; the fleet's names stay.
  RosBindings c = resolve_ros_bindings(load(fleet_yaml("", "", "{pose: {topic: /abs/odom}}")), {});
  EXPECT_TRUE(apply_remaps(c, {2}, parse_ros_args({"-r", "__ns:=/base7", "-r", "cmd_vel:=cmd"})).empty());
  EXPECT_EQ(c.robot(2).cmd_vel_topic, "/base7/cmd");
  EXPECT_EQ(c.robot(2).pose_topic, "/abs/odom");
  EXPECT_EQ(c.topics().broadcast(2), "rt/robot2/cotrack/broadcast");
  // Bad rules.
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"-r"}, {"-r", "cmd_vel"}, {"-r", "cmd vel:=x"}, {"-r", "a:=b c"},
                                             {"--param", "x:=1"}, {"-r", "__node:=x"}, {"-r", "node:cmd_vel:=x"}})
    EXPECT_THROW(parse_ros_args(bad), InputError) << bad.back();
  RosBindings d = resolve_ros_bindings(load(fleet_yaml("", "", "")), {});
  EXPECT_THROW(apply_remaps(d, {1, 2}, parse_ros_args({"-r", "__ns:=/x"})), InputError);  // one node's namespace
}

TEST(OdomOrigin, ComposingWithTheInverseIsTheIdentityAndHeadingsAddExactly) {
  SplitMix64 rng(20);
  auto uniform = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
  for (int n = 0; n < 1000; ++n) {
    const Pose p{uniform(-10, 10), uniform(-10, 10), uniform(-20, 20)};
    const Pose q{uniform(-10, 10), uniform(-10, 10), uniform(-3.14, 3.14)};
    const Pose id = compose(p, inverse(p));
    EXPECT_NEAR(id.x, 0, 1e-13);
    EXPECT_NEAR(id.y, 0, 1e-13);
    EXPECT_EQ(id.theta, 0.0);
    // O = P ⊕ p₀⁻¹ puts the first odometry p₀ at the scenario pose P; its heading exactly P − p₀.
    const Pose o = odom_origin_from(p, q);
    EXPECT_EQ(o.theta, p.theta - q.theta);
    const Pose back = compose(o, q);
    EXPECT_NEAR(back.x, p.x, 1e-12);
    EXPECT_NEAR(back.y, p.y, 1e-12);
    EXPECT_NEAR(back.theta, p.theta, 1e-14);
    // odom_of inverts compose: what a base booted at O reports, and back.
    const Pose in_odom = odom_of(o, p);
    EXPECT_NEAR(in_odom.x, q.x, 1e-12);
    EXPECT_NEAR(in_odom.y, q.y, 1e-12);
    EXPECT_EQ(in_odom.theta, p.theta - o.theta);
  }
  // Closed form: a frame at (1, 2, π/2) sees (1, 0, 0) at (1, 3, π/2).
  const Pose w = compose({1, 2, M_PI / 2}, {1, 0, 0});
  EXPECT_NEAR(w.x, 1, 1e-15);
  EXPECT_NEAR(w.y, 3, 1e-15);
  EXPECT_EQ(w.theta, M_PI / 2);
}

TEST(PoseInput, FixesTheOriginFromTheFirstOdometryBeforeT0AndRefusesOtherFrames) {
  const RosBindings b = resolve_ros_bindings(load(fleet_yaml("", "", "")), {});
  const Pose scenario{-0.33, -0.4, -M_PI / 6};
  PoseInput in(b.robot(1), scenario);
  // A message in another frame: refused and counted, never used (nor for the origin).
  EXPECT_EQ(in.take("world", {5, 5, 0}, -1.0).verdict, PoseInput::Verdict::wrong_frame);
  EXPECT_EQ(in.wrong_frames(), 1u);
  EXPECT_FALSE(in.origin());
  // The first odometry before t_0: the base booted 0.1 m behind and 0.2 rad off where the
  // scenario puts it now.
  const Pose first{0.1, 0.0, 0.2};
  const PoseInput::Result r = in.take("robot1/odom", first, -0.5);
  ASSERT_EQ(r.verdict, PoseInput::Verdict::used);
  EXPECT_NEAR(r.world.x, scenario.x, 1e-15);
  EXPECT_NEAR(r.world.y, scenario.y, 1e-15);
  EXPECT_NEAR(r.world.theta, scenario.theta, 1e-15);
  ASSERT_TRUE(in.origin());
  // Later odometry goes through the same origin: 1 m ahead in odom is 1 m along the origin's heading.
  const Pose o = *in.origin();
  const PoseInput::Result later = in.take("robot1/odom", {1.1, 0.0, 0.2}, 3.0);
  EXPECT_NEAR(later.world.x, scenario.x + std::cos(o.theta), 1e-14);
  EXPECT_NEAR(later.world.y, scenario.y + std::sin(o.theta), 1e-14);
  // The world heading is wrapped, for the unwrapper after it: a turn past π comes out in (−π, π].
  const PoseInput::Result turned = in.take("robot1/odom", {0.1, 0.0, 3.1}, 4.0);
  EXPECT_LE(std::abs(turned.world.theta), M_PI);
  EXPECT_NEAR(std::remainder(turned.world.theta - (o.theta + 3.1), 2 * M_PI), 0.0, 1e-14);
  EXPECT_EQ(in.wrong_frames(), 1u);

  // A node (re)started after t_0 without an origin cannot fix one: the robot is elsewhere by
  // then. Given one (the launch's --odom-origin), it uses that.
  PoseInput late(b.robot(1), scenario);
  EXPECT_EQ(late.take("robot1/odom", first, 0.5).verdict, PoseInput::Verdict::no_origin);
  EXPECT_EQ(late.without_origin(), 1u);
  late.set_origin(o);
  const PoseInput::Result again = late.take("robot1/odom", {1.1, 0.0, 0.2}, 3.0);
  EXPECT_EQ(again.world.x, later.world.x);
  EXPECT_EQ(again.world.y, later.world.y);

  // pose.source world: the pose as it is, in "world" only.
  const RosBindings w = resolve_ros_bindings(load(fleet_yaml("{pose: {source: world}}", "", "")), {});
  PoseInput world(w.robot(2), {1, 2, 3});
  EXPECT_EQ(world.take("world", {7, 8, 0.5}, 9.0).world.x, 7.0);
  EXPECT_EQ(world.take("robot2/odom", {7, 8, 0.5}, 9.0).verdict, PoseInput::Verdict::wrong_frame);
}

TEST(PoseInput, AGivenOriginIsUsedFromTheFirstMessage) {
  const RosBindings b = resolve_ros_bindings(load(fleet_yaml("", "{odom_origin: [1, 2, pi/2]}", "")), {});
  PoseInput in(b.robot(1), {-0.33, -0.4, -M_PI / 6});
  const PoseInput::Result r = in.take("robot1/odom", {1, 0, 0}, 5.0);
  ASSERT_EQ(r.verdict, PoseInput::Verdict::used);
  EXPECT_NEAR(r.world.x, 1, 1e-15);
  EXPECT_NEAR(r.world.y, 3, 1e-15);
}

TEST(OdomOrigin, TextRoundTripsExactly) {
  const Pose o{-0.33, 1.0 / 3.0, -M_PI / 6};
  const auto [robot, back] = parse_odom_origin(odom_origin_text(3, o));
  EXPECT_EQ(robot, 3);
  EXPECT_EQ(back.x, o.x);
  EXPECT_EQ(back.y, o.y);
  EXPECT_EQ(back.theta, o.theta);
  EXPECT_FALSE(parse_odom_origin("1,2,3").first);
  for (const char* bad : {"", "1,2", "1,2,3,4", "x=1,2,3", "0=1,2,3", "1,2,nan", "1;2;3"})
    EXPECT_THROW(parse_odom_origin(bad), InputError) << bad;
}

// As diff_drive_controller's cmd_vel_timeout: a base whose last command is older stops, from
// the instant the command timed out, exactly where the arc had taken it.
TEST(SimulatedBase, StopsWhenItsLastCommandIsOlderThanTheTimeout) {
  constexpr std::int64_t kS = 1'000'000'000;
  SimulatedBase base({0, 0, 0}, 0, std::nullopt, kS / 2);
  base.command({1.0, 0.0}, 1 * kS);
  EXPECT_DOUBLE_EQ(base.pose_at(1 * kS + kS / 4).x, 0.25);  // moving within the timeout
  EXPECT_EQ(base.velocity_at(1 * kS + kS / 4).v, 1.0);
  EXPECT_FALSE(base.timed_out(1 * kS + kS / 2 - 1));
  EXPECT_TRUE(base.timed_out(1 * kS + kS / 2));
  EXPECT_DOUBLE_EQ(base.pose_at(1 * kS + kS / 2).x, 0.5);
  EXPECT_DOUBLE_EQ(base.pose_at(4 * kS).x, 0.5);  // stopped at 1.5 s, and stays
  EXPECT_EQ(base.velocity_at(4 * kS).v, 0.0);
  base.command({-1.0, 0.0}, 5 * kS);  // a new command moves it from where it stopped
  EXPECT_DOUBLE_EQ(base.pose_at(5 * kS + kS / 10).x, 0.4);
  // Commands 0.4 s apart keep it going (the node's 50 Hz is 0.02 s apart).
  SimulatedBase fed({0, 0, 0}, 0, std::nullopt, kS / 2);
  for (int k = 0; k < 10; ++k) fed.command({1.0, 0.0}, k * (4 * kS / 10));
  EXPECT_NEAR(fed.pose_at(36 * kS / 10 + kS / 10).x, 3.7, 1e-12);
  // Without a timeout a command is held for ever, as before.
  SimulatedBase held({0, 0, 0}, 0);
  held.command({1.0, 0.0}, 0);
  EXPECT_DOUBLE_EQ(held.pose_at(10 * kS).x, 10.0);
}

}  // namespace
}  // namespace cotrack::runtime
