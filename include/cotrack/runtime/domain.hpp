#pragma once
// Which DDS domain a process joins, and the names of the topics in it.
//
// Domain: `--domain D` if given, else the environment's ROS_DOMAIN_ID, else 0 — as ROS 2.
// Valid ids are 0..232 (DDSI's port mapping, 7400 + 250·d + offsets, must fit 16 bits; ROS 2
// recommends 0..101 on Linux). Anything else is an InputError naming where it came from.
//
// Topics: ROS 2's `rt/` prefix before the ROS name. Robot I of a fleet whose robots are named
// `<prefix>I` (prefix "robot" by default, e.g. "tb3_" for tb3_1, tb3_2, …), unless its binding
// (runtime/ros_bindings.hpp: the scenario's `ros` keys) names its namespace, its cmd_vel and its
// pose topic otherwise (bind()): <ns> below is then its namespace, and cmd_vel and odom the
// topics it names:
//   rt/<prefix>I/cmd_vel            geometry_msgs/Twist or TwistStamped   (node → base)
//   rt/<prefix>I/odom               nav_msgs/Odometry                     (base → node)
//   rt/<prefix>I/cotrack/broadcast  cotrack_msgs/Broadcast                (node → neighbours)
//   rt/leader/cotrack/broadcast     cotrack_msgs/Broadcast                (leader → pinned robots)
//   rt/<prefix>I/cotrack/ready      cotrack_msgs/Ready                    (node → lockstep simulator, sim time)
//   rt/<prefix>I/cotrack/started    cotrack_msgs/Ready                    (node → launch, once, transient-local)
//   rt/leader/odom                  nav_msgs/Odometry                     (leader → viewers)
//   rt/cotrack/origin               cotrack_msgs/Origin                   (leader → all, transient-local)
//   rt/clock                        rosgraph_msgs/Clock                   (simulator → all, --sim-time)
//   rt/tf                           tf2_msgs/TFMessage                    (plant: odom → base_link; leader)
//   rt/tf_static                    tf2_msgs/TFMessage                    (node: world → odom, transient-local)
//   ros_discovery_info              rmw_dds_common/ParticipantEntitiesInfo (every participant; no rt/)

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace cotrack::runtime {

inline constexpr std::uint32_t kMaxDomainId = 232;

/// The domain id from the command line's value (empty: not given), else ROS_DOMAIN_ID, else 0.
/// InputError with the source ("--domain" or "ROS_DOMAIN_ID") when it is not an integer 0..232.
std::uint32_t resolve_domain_id(std::string_view command_line_value);

/// "1,3,5-8" → {1, 3, 5, 6, 7, 8} (ascending, no repeats), each in 1..num_robots; empty text:
/// all robots. InputError ("--robots") otherwise.
std::vector<int> parse_robot_list(std::string_view text, int num_robots);

class TopicNames {
 public:
  /// InputError ("--robot-prefix") unless `<prefix>1` is a valid ROS name token: letters,
  /// digits and single underscores, starting with a letter.
  explicit TopicNames(std::string robot_prefix = "robot");

  const std::string& robot_prefix() const noexcept { return prefix_; }
  /// Robot `robot`'s names from its binding: `ros_namespace` absolute ("/tb3_0", not "/"),
  /// `cmd_vel` and `pose` as DDS topics ("rt/tb3_0/cmd_vel", "rt/vrpn_mocap/robot1/pose").
  void bind(int robot, std::string ros_namespace, std::string cmd_vel, std::string pose);
  /// `<prefix>I`, or its bound namespace without the leading '/': the robot's ROS namespace.
  std::string robot_name(int robot) const;
  /// The robot's ROS namespace as ROS 2's graph shows it, `/<prefix>I`: where its node
  /// (cotrack_node) appears in `ros2 node list` (runtime/ros_graph.hpp). The one place a
  /// robot's namespace is made, so that per-robot bindings can change it.
  std::string ros_namespace(int robot) const;
  std::string cmd_vel(int robot) const;
  /// Its pose topic: odometry (nav_msgs/Odometry) or, bound so, a pose (geometry_msgs/PoseStamped).
  std::string odom(int robot) const;
  /// Robot `robot`'s broadcasts; robot 0 is the leader: rt/leader/cotrack/broadcast.
  std::string broadcast(int robot) const;
  /// Robot `robot`'s answers to the simulated clock (cotrack_msgs/Ready).
  std::string ready(int robot) const;
  /// Robot `robot`'s node announcing that it is up (cotrack_msgs/Ready, robot_id = robot):
  /// its topics exist and it waits for the leader's origin (runtime/launch.hpp waits for it).
  std::string started(int robot) const;

  static std::string leader_broadcast() { return "rt/leader/cotrack/broadcast"; }
  static std::string leader_odom() { return "rt/leader/odom"; }
  static std::string origin() { return "rt/cotrack/origin"; }
  static std::string clock() { return "rt/clock"; }
  static std::string tf() { return "rt/tf"; }
  static std::string tf_static() { return "rt/tf_static"; }
  /// rmw_dds_common's graph topic: not a ROS topic, so without the rt/ prefix.
  static std::string discovery() { return "ros_discovery_info"; }

 private:
  struct Bound {
    std::string name, cmd_vel, pose;
  };
  std::string prefix_;
  std::map<int, Bound> bound_;
};

}  // namespace cotrack::runtime
