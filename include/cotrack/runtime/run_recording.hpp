#pragma once
// A simulated run (`cotrack run --mcap FILE`) written as the topics a fleet of cotrack
// processes publishes over DDS (docs/runtime.md, "Topics"; docs/recording.md), in an MCAP
// file of the ros2 profile (runtime/ros2_mcap.hpp).
//
// At each output time t (log time = publish time = t in nanoseconds of simulated time, the
// origin t = 0; every header stamp = t):
//
//   /leader/odom                   nav_msgs/Odometry: the leader's pose and (v0, ω0)(t), frames
//                                  world → leader, as `cotrack leader` sends it
//   /<prefix>I/odom                nav_msgs/Odometry: robot I's world pose and the (v, ω) its base
//                                  applies, frames world → <prefix>I/base_link, as the plant sends it
//   /<prefix>I/cmd_vel             geometry_msgs/Twist (or TwistStamped, header frame
//                                  <prefix>I/base_link): the (v, ω) robot I's law commands from t
//                                  on, before a drive saturates it, as `cotrack node` sends it
//   /leader/cotrack/broadcast      cotrack_msgs/Broadcast: robot_id 0, sample k, the leader's pose
//   /<prefix>I/cotrack/broadcast   cotrack_msgs/Broadcast: robot I's offset-shifted pose
//                                  (x − p^x, y − p^y, θ) at sample k
//
// and once, at t = 0, /cotrack/origin (std_msgs/Header: stamp 0, frame_id "sim"). The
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
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

struct RunRecordingOptions {
  std::string robot_prefix = "robot";
  CmdVelType cmd_vel = CmdVelType::twist;
  bool chunked = true;
};

class RunRecording {
 public:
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
  Ros2McapWriter mcap_;
  bool leader_broadcasts_ = false, robot_broadcasts_ = false;
  std::uint16_t origin_ = 0, leader_odom_ = 0, leader_broadcast_ = 0;
  std::vector<std::uint16_t> odom_, cmd_vel_, broadcast_;  // per robot 1..N at [I − 1]
  std::vector<std::string> base_frames_;
  bool origin_written_ = false;
};

}  // namespace cotrack::runtime
