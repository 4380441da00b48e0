#pragma once
// The messages cotrack exchanges over DDS, as plain C++ values with exactly ROS 2's fields.
//
// Each struct mirrors one IDL type under idl/ (ROS 2's DDS name in the comment); the runtime
// converts between these and the C types idlc generates, so nothing above the runtime layer
// sees generated code. Numbers are kept as they travel: headings inside quaternions are
// wrapped to (−π, π], times are (sec, nanosec) pairs. conversions.hpp turns them into
// cotrack's poses, velocities and seconds.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cotrack::runtime::wire {

/// builtin_interfaces::msg::dds_::Time_ — nanosec in [0, 1e9).
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};

/// std_msgs::msg::dds_::Header_
struct Header {
  Time stamp;
  std::string frame_id;
};

/// geometry_msgs::msg::dds_::Vector3_
struct Vector3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// geometry_msgs::msg::dds_::Point_
struct Point {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// geometry_msgs::msg::dds_::Quaternion_ (default: the identity, as in ROS 2)
struct Quaternion {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};

/// geometry_msgs::msg::dds_::Pose_
struct Pose {
  Point position;
  Quaternion orientation;
};

/// geometry_msgs::msg::dds_::PoseStamped_ (motion capture: a body's pose in header.frame_id)
struct PoseStamped {
  Header header;
  Pose pose;
};

/// geometry_msgs::msg::dds_::PoseWithCovariance_ (row-major 6×6: x, y, z, rot x, rot y, rot z)
struct PoseWithCovariance {
  Pose pose;
  std::array<double, 36> covariance{};
};

/// geometry_msgs::msg::dds_::Twist_
struct Twist {
  Vector3 linear;
  Vector3 angular;
};

/// geometry_msgs::msg::dds_::TwistStamped_
struct TwistStamped {
  Header header;
  Twist twist;
};

/// geometry_msgs::msg::dds_::TwistWithCovariance_
struct TwistWithCovariance {
  Twist twist;
  std::array<double, 36> covariance{};
};

/// nav_msgs::msg::dds_::Odometry_ — pose in header.frame_id, twist in child_frame_id.
struct Odometry {
  Header header;
  std::string child_frame_id;
  PoseWithCovariance pose;
  TwistWithCovariance twist;
};

/// rosgraph_msgs::msg::dds_::Clock_
struct Clock {
  Time clock;
};

/// cotrack_msgs::msg::dds_::Broadcast_ (msg/Broadcast.msg): robot `robot_id` (0: the leader)
/// at t_k = k·T0, its offset-shifted pose (θ unwrapped); header.stamp = when it was sent.
struct Broadcast {
  Header header;
  std::int32_t robot_id = 0;
  std::int64_t k = 0;
  double x = 0.0, y = 0.0, theta = 0.0;
};

/// cotrack_msgs::msg::dds_::Ready_ (msg/Ready.msg): node `robot_id` has done all it had due
/// at or before header.stamp on the simulated clock, has nothing due before `until`, and has
/// published `commands` cmd_vel messages so far. A lockstep simulator moves its clock past
/// `until` only after the node's next Ready (runtime/plant.hpp).
struct Ready {
  Header header;
  std::int32_t robot_id = 0;
  Time until;
  std::uint64_t commands = 0;
};

/// cotrack_msgs::msg::dds_::Origin_ (msg/Origin.msg): the leader's t = 0, `stamp` on the clock
/// `clock` names (kSystem: the system clock; kSim: the newest /clock).
struct Origin {
  static constexpr std::uint8_t kSystem = 0;
  static constexpr std::uint8_t kSim = 1;
  Time stamp;
  std::uint8_t clock = kSystem;
};

/// geometry_msgs::msg::dds_::Transform_
struct Transform {
  Vector3 translation;
  Quaternion rotation;
};

/// geometry_msgs::msg::dds_::TransformStamped_ — child_frame_id's pose in header.frame_id.
struct TransformStamped {
  Header header;
  std::string child_frame_id;
  Transform transform;
};

/// tf2_msgs::msg::dds_::TFMessage_ (rt/tf, rt/tf_static)
struct TFMessage {
  std::vector<TransformStamped> transforms;
};

/// rmw_dds_common::msg::dds_::Gid_: a DDS GUID (16 bytes, wire order), zero-padded to the
/// distro's size (Jazzy 16, Humble 24; runtime/ros_graph.hpp).
struct Gid {
  std::vector<std::uint8_t> data;
};

/// rmw_dds_common::msg::dds_::NodeEntitiesInfo_: one ROS node and its endpoints.
struct NodeEntitiesInfo {
  std::string node_namespace;
  std::string node_name;
  std::vector<Gid> reader_gid_seq;
  std::vector<Gid> writer_gid_seq;
};

/// rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_ (ros_discovery_info): a participant's
/// GID and its nodes.
struct ParticipantEntitiesInfo {
  Gid gid;
  std::vector<NodeEntitiesInfo> node_entities_info_seq;
};

/// Whether a received message may be used: every floating-point field finite and every
/// Time's nanosec below 1e9. The readers drop (and count) the messages that are not.
bool is_valid(const Time& m) noexcept;
bool is_valid(const Header& m) noexcept;
bool is_valid(const Twist& m) noexcept;
bool is_valid(const TwistStamped& m) noexcept;
bool is_valid(const Odometry& m) noexcept;
bool is_valid(const PoseStamped& m) noexcept;
bool is_valid(const TFMessage& m) noexcept;
bool is_valid(const Clock& m) noexcept;
bool is_valid(const Broadcast& m) noexcept;
bool is_valid(const Ready& m) noexcept;
bool is_valid(const Origin& m) noexcept;  ///< also: clock is kSystem or kSim

}  // namespace cotrack::runtime::wire
