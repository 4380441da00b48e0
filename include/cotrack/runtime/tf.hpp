#pragma once
// cotrack's frames on ROS 2's TF (tf2_msgs/TFMessage on rt/tf and rt/tf_static), so that RViz,
// Foxglove and Nav2 can place the robots and the leader together.
//
// The tree (REP 105, with a fleet's shared frame `world` above each robot's odometry frame):
//
//   world ─┬─ <ns>/odom ── <ns>/base_link     per robot: world → odom static, from its node;
//          │                                 odom → base_link on /tf, from its base (the plant)
//          └─ leader/base_link               the leader's reference pose, on /tf, from the leader
//
// Each robot's world → odom is where its odometry starts in the world: its binding's
// odom_origin, or fixed by its node from the first odometry (runtime/ros_bindings.hpp).
// /tf_static: reliable, transient-local, keep-last 1, as tf2_ros's StaticTransformBroadcaster:
// one message holds all of a publisher's static transforms. /tf: reliable, volatile,
// keep-last 100. No transform is stamped after the moment it is published (a TF from the
// future is an error for most consumers): callers publish at or after the stamp.

#include <string>

#include "cotrack/model/pose.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/wire.hpp"

namespace cotrack::runtime {

/// The fleet's shared frame, and the leader's body frame.
inline constexpr const char* kWorldFrame = "world";
inline constexpr const char* kLeaderBaseFrame = "leader/base_link";

/// A robot's odometry and body frames.
struct RobotFrames {
  std::string odom;  ///< `<prefix>I/odom`
  std::string base;  ///< `<prefix>I/base_link`
};
/// The default frames of robot `robot`: its namespace (TopicNames::ros_namespace, without
/// the leading '/') then `/odom` and `/base_link`.
RobotFrames robot_frames(const TopicNames& topics, int robot);

/// The transform parent → child whose child frame stands at `pose` in the parent (planar:
/// translation (x, y, 0), rotation by θ about z), stamped `stamp`.
wire::TransformStamped planar_transform(const Pose& pose, wire::Time stamp, std::string parent, std::string child);

/// A writer of tf2_msgs/TFMessage on rt/tf (dynamic) or rt/tf_static (static).
class TfWriter {
 public:
  enum class Kind { dynamic, static_ };
  TfWriter(const Participant& participant, Kind kind);
  ~TfWriter();
  TfWriter(const TfWriter&) = delete;
  TfWriter& operator=(const TfWriter&) = delete;

  /// Publishes m (DdsError on failure).
  void write(const wire::TFMessage& m);
  dds_entity_t handle() const noexcept { return writer_.get(); }
  std::uint32_t matched_readers() const;

 private:
  std::string topic_name_;
  Entity topic_;
  Entity writer_;
};

}  // namespace cotrack::runtime
