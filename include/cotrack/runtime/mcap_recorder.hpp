#pragma once
// Records a fleet's topics as they go over DDS into an MCAP file of the ros2 profile
// (runtime/ros2_mcap.hpp), as `ros2 bag record -s mcap` would: `cotrack launch --mcap FILE`.
//
// Subscribed, on a participant of its own, for robots I of the scenario and the leader:
//   rt/<prefix>I/odom, rt/<prefix>I/cmd_vel (Twist or TwistStamped), rt/<prefix>I/cotrack/broadcast,
//   rt/<prefix>I/cotrack/started (a node's announcement, transient-local), rt/leader/odom,
//   rt/leader/cotrack/broadcast, rt/cotrack/origin, rt/tf (the bases' odom → base_link, the
//   leader's world → leader/base_link), rt/tf_static (each node's world → <prefix>I/odom: where
//   the robot's odometry stands in the world, REP 105), and under sim time rt/clock and
//   rt/<prefix>I/cotrack/ready.
// Each sample is stored as the bytes it arrived in (dds_takecdr: the serialized payload with its
// 4-byte encapsulation header, which is what rosbag2 stores), undecoded and unchecked: a
// recording shows what went over the wire. A topic's channel is written at its first sample,
// so topics nobody published are absent.
//
// Times: log time = when the recorder took the sample, on the system clock, or under sim time
// (`ros2 bag record --use-sim-time`) the newest rt/clock it has taken (0 before the first);
// publish time = the writer's source timestamp (DDS sample info, its system clock).
//
// QoS: every reader subscribes best effort, volatile, keep-last 1000: it matches any publisher
// and never slows a reliable one down. The transient-local topics (the origin, the nodes'
// started, /tf_static) are read reliable and transient-local, so that what was sent before the recorder
// matched is had too. The channels' offered_qos_profiles are the
// profiles cotrack's processes publish with (runtime/dds.hpp), not discovered from the writers.
//
// A thread of its own takes the samples (a waitset, woken by any reader or every 50 ms) and
// writes them; close() takes what is left, stops it and writes the file. Destroyed without
// close(), it leaves no file (io/mcap_writer.hpp).

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/runtime/dds.hpp"

namespace cotrack::runtime {

struct McapRecorderOptions {
  std::string robot_prefix = "robot";
  CmdVelType cmd_vel = CmdVelType::twist;
  bool sim_time = false;  ///< log times on rt/clock; also records rt/clock and the nodes' Ready
  bool chunked = true;
  ParticipantSecurity security;  ///< its participant's (enclave /cotrack/recorder when secured)
  /// The robots' bindings (runtime/ros_bindings.hpp): their topics and types as bound; none:
  /// robot_prefix and cmd_vel for every robot. The poses are recorded as they travel, in
  /// their own frames (REP 105: each robot's odom frame; its world pose is in the nodes'
  /// /tf_static and in the launch's trajectory.csv).
  std::optional<RosBindings> bindings;
};

class McapRecorder {
 public:
  /// Joins `domain_id`, subscribes and starts recording into `file` (written under a temporary
  /// name until close()). `key`: the option that named the file, for error messages.
  McapRecorder(std::uint32_t domain_id, const std::vector<int>& robot_ids, std::filesystem::path file,
               McapRecorderOptions options = {}, std::string key = "--mcap");
  McapRecorder(const McapRecorder&) = delete;
  McapRecorder& operator=(const McapRecorder&) = delete;
  ~McapRecorder();

  /// Takes what is waiting, stops the thread and writes the file into place. An error of the
  /// thread (a failed write) is thrown here.
  void close();

  /// Samples recorded so far.
  std::uint64_t messages() const noexcept { return messages_.load(); }
  /// The robots' odometry readers that have matched a writer (the launch starts the leader once
  /// every base is heard, this recorder's readers included).
  std::size_t robot_odometry_matched() const;

 private:
  struct State;
  void run();
  void take_all();
  void take(const std::vector<std::size_t>& which);

  Participant participant_;
  std::unique_ptr<State> state_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> messages_{0};
  std::thread thread_;
  bool closed_ = false;
};

}  // namespace cotrack::runtime
