#pragma once
// A simulated run (`cotrack run --mcap FILE`) written as the topics a fleet of cotrack
// processes publishes over DDS (docs/runtime.md, "Topics"; docs/recording.md), in an MCAP
// file of the ros2 profile (runtime/ros2_mcap.hpp).
//
// The robots' topics, types and frames are their ROS 2 bindings (runtime/ros_bindings.hpp:
// the scenario's runtime.ros and robots[].ros over the options' fleet-wide defaults), so that
// the file is what a launch of the same scenario records (runtime/mcap_recorder.hpp). At each
// output time t (log time = publish time = t in nanoseconds of simulated time, the origin
// t = 0; every header stamp = t):
//
//   /leader/odom                   nav_msgs/Odometry: the leader's pose and (v0, ω0)(t), frames
//                                  world → leader, as `cotrack leader` sends it
//   /tf                            world → leader/base_link (the leader's message), and one
//                                  message with every base's <pose frame> → <base frame> (the
//                                  plant's)
//   <pose topic> (/robotI/odom)    robot I's pose as its base reports it: with pose.source odom
//                                  (REP 105, the default) nav_msgs/Odometry in its own odom frame
//                                  (robotI/odom), from zero where it stood at t = 0 (or from its
//                                  odom_origin), child robotI/base_link, the (v, ω) its base
//                                  applies; source world: the same in the world frame; source
//                                  pose: geometry_msgs/PoseStamped in the world frame
//   <cmd_vel topic> (/robotI/cmd_vel)  geometry_msgs/Twist or TwistStamped (header frame its
//                                  base frame), as bound: the (v, ω) robot I's law commands from
//                                  t on, before a drive saturates it, as `cotrack node` sends it
//   /leader/cotrack/broadcast      cotrack_msgs/Broadcast: robot_id 0, sample k, the leader's pose
//   /robotI/cotrack/broadcast      cotrack_msgs/Broadcast: robot I's offset-shifted pose
//                                  (x − p^x, y − p^y, θ) at sample k
//
// and once, at t = 0, /cotrack/origin (std_msgs/Header: stamp 0, frame_id "sim") and
// /tf_static with world → robotI/odom (the odometry's origin in the world) of every robot whose
// pose is odometry, as the nodes publish it. The
// broadcasts are written at the output times that are sampling instants t = k·T0 of a
// sampled law (within 1e-9·T0), as a periodic fleet sends them there; the robots' are left out
// where the simulated robots do not send their pose at every t_k — the continuous laws, an event
// trigger, robot clocks of their own, sensing noise or compensation (they send a measured or
// predicted pose) — rather than written with what no robot sent. QoS metadata: the profiles
// cotrack's processes publish with (runtime/dds.hpp).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/ros2_mcap.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

/// The fleet-wide defaults under the scenario's bindings (as `cotrack launch --robot-prefix`,
/// `--cmd-vel`).
struct RunRecordingOptions {
  std::string robot_prefix = "robot";
  CmdVelType cmd_vel = CmdVelType::twist;
  bool chunked = true;
};

class RunRecording {
 public:
  /// InputError (naming the key) for bindings that make no fleet, as a launch would refuse them.
  RunRecording(const Scenario& scenario, std::filesystem::path file, RunRecordingOptions options = {});
  /// The messages of one output time (sample.t ≥ 0, poses leader first).
  void add(const Sample& sample);
  /// Writes the summary and renames the file into place (io/mcap_writer.hpp).
  void close() { mcap_.close(); }
  /// Whether the robots' broadcasts are written (see above).
  bool broadcasts() const noexcept { return robot_broadcasts_; }

 private:
  const Scenario& scenario_;
  RunRecordingOptions options_;
  RosBindings bindings_;
  Ros2McapWriter mcap_;
  bool leader_broadcasts_ = false, robot_broadcasts_ = false;
  std::uint16_t origin_ = 0, tf_static_ = 0, tf_ = 0, leader_odom_ = 0, leader_broadcast_ = 0;
  std::vector<std::uint16_t> pose_, cmd_vel_, broadcast_;  // per robot 1..N at [I − 1]
  std::vector<Pose> odom_origins_;                         // the world pose of each odometry's origin
  bool origin_written_ = false;
};

}  // namespace cotrack::runtime
