#pragma once
// Every topic of a fleet subscribed as serialized samples, on a participant the caller owns:
// what `cotrack launch --mcap` records (runtime/mcap_recorder.hpp) and what the live bridge
// forwards to Foxglove clients (runtime/live_bridge.hpp), subscribed one way for both.
//
// Topics (runtime/domain.hpp's TopicNames), for robots I of the scenario and the leader, in
// this order: rt/clock (with `clock`), rt/leader/odom, each rt/<prefix>I/odom, rt/cotrack/origin,
// rt/leader/cotrack/broadcast, then per robot rt/<prefix>I/cmd_vel (Twist or TwistStamped),
// rt/<prefix>I/cotrack/broadcast, rt/<prefix>I/cotrack/ready (with `ready`),
// rt/<prefix>I/cotrack/started (with `started`); then rt/tf and rt/tf_static (with `tf`).
//
// Each sample is handed over as the bytes it arrived in (dds_takecdr: the serialized payload
// with its 4-byte encapsulation header), undecoded and unchecked.
//
// QoS: every reader subscribes best effort, volatile, keep-last 1000: it matches any publisher
// and never slows a reliable one down. The transient-local topics (the origin, the nodes'
// started, /tf_static) are read reliable and transient-local, so that what was sent before the
// reader matched is had too. `offered` is the profile cotrack's processes publish with
// (runtime/dds.hpp), not one discovered from the writers.

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/ros_bindings.hpp"

namespace cotrack::runtime {

enum class FleetTopicKind { clock, odometry, origin, broadcast, cmd_vel, ready, started, tf, tf_static };

struct FleetTopic {
  std::string dds_topic;  ///< "rt/robot1/odom"
  std::string ros_type;   ///< "nav_msgs/msg/Odometry"
  QosProfile offered;
  FleetTopicKind kind = FleetTopicKind::odometry;
  int robot = -1;  ///< 0 the leader, I robot I, -1 the fleet's (clock, origin, tf)
  Entity topic, reader, condition;
};

struct FleetTopicOptions {
  std::string robot_prefix = "robot";
  CmdVelType cmd_vel = CmdVelType::twist;
  bool clock = false;    ///< rt/clock
  bool ready = false;    ///< the nodes' Ready to a lockstep simulator
  bool started = true;   ///< the nodes' announcements
  bool tf = false;       ///< rt/tf, rt/tf_static
  /// The robots' bindings (runtime/ros_bindings.hpp): each robot's topics and types as bound
  /// (a motion-capture pose as geometry_msgs/PoseStamped); none: robot_prefix and cmd_vel.
  std::optional<RosBindings> bindings;
};

class FleetTopicReaders {
 public:
  FleetTopicReaders(const Participant& participant, const std::vector<int>& robot_ids, const FleetTopicOptions& options);

  const std::vector<FleetTopic>& topics() const noexcept { return topics_; }
  /// The robots' odometry readers that have matched a writer.
  std::size_t robot_odometry_matched() const;
  /// Waits until a sample is waiting on any reader, at most `timeout_ns`; returns the topics
  /// (indices into topics()) that have one, so that only those are taken (a fleet of 20 robots
  /// has 100 readers: looking into each at every wake-up costs more than the samples).
  const std::vector<std::size_t>& wait(std::int64_t timeout_ns);

  /// A sample: which topic (index into topics()), its bytes, the writer's source timestamp,
  /// when it was taken (system clock, ns) and which writer sent it (DDS's publication handle).
  using Sink = std::function<void(std::size_t topic, std::span<const std::uint8_t> bytes, std::int64_t source_ns,
                                  std::int64_t taken_ns, std::uint64_t publisher)>;
  /// Takes every sample waiting, topic by topic in order, each handed to `sink`.
  void take_all(const Sink& sink);
  /// Takes every sample waiting on the topics `which` (as wait() returns them).
  void take(const std::vector<std::size_t>& which, const Sink& sink);

 private:
  const Participant& participant_;
  std::vector<FleetTopic> topics_;
  std::vector<std::size_t> robot_odometry_;
  Entity waitset_;
  std::vector<std::uint8_t> bytes_;
  std::vector<dds_attach_t> triggered_;
  std::vector<std::size_t> ready_;
  void take_topic(std::size_t index, const Sink& sink);
};

}  // namespace cotrack::runtime
