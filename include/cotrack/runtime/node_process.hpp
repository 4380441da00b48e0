#pragma once
// Robot i's controller as a process on the network (`cotrack node SCENARIO --robot I`): the
// transport around NodeCore (runtime/node_core.hpp).
//
// A process may host several robots' controllers (`--robots 1-10`), as a ROS 2 component
// container hosts several nodes: one DDS participant, one clock and one control loop for all,
// each robot with its own NodeCore, topics, odometry and report, exactly as if alone. Nothing
// about the law changes: each robot reads the clock afresh before its turn (so the host's work
// for the robots before it counts in its sampling jitter), and a broadcast between two robots
// of one host still goes through DDS (Cyclone hands it over in memory) and the receive-step
// channel. What it saves on a machine shared by many robots is the processes: at each t_k one
// wake-up and one receive thread per host, not per robot (docs/runtime.md, "Jitter").
//
// On the system clock that loop is run by control threads, one per core (two by default),
// each pinned to its core and each sleeping to the same due instant; whichever wakes first
// takes the host's turn (runtime/control_threads.hpp, which says why: on a virtual machine a
// vCPU is taken away for milliseconds at a time, and the thread queued on it waits with it).
//
// It waits for the leader's time origin (rt/cotrack/origin, transient-local) and for DDS to
// match its topics with its in-neighbours', out-neighbours' and base's (at most
// connect_wait_s). Before t_0 it tells each base to stand still (a zero cmd_vel), and on the
// system clock each robot's broadcast of sample 0 goes out T0/2 ahead, stamped t_0
// (NodeOptions::start_lead_s: at rest, its pose at t_0 is its pose then). Then, on the
// fleet's clock (system, or rt/clock under --sim-time), reads its own pose as its binding says
// (runtime/ros_bindings.hpp; by default rt/<prefix>I/odom, nav_msgs/Odometry in <prefix>I/odom,
// REP 105, made a world pose through the odometry origin: the heading unwrapped from the first
// message on, runtime.initial_branch; a message in another frame refused and counted), the broadcasts of its in-neighbours only (rt/<prefix>j/cotrack/
// broadcast, rt/leader/cotrack/broadcast for j = 0), and publishes its own broadcast at each
// t_k and cmd_vel (Twist or TwistStamped) at the command rate. Times inside are seconds since
// the origin: a message stamped s (ns) is at (s − origin)·1e-9.
//
// Under sim time it also answers the clock, for a lockstep simulator (cotrack plant
// --lockstep): after doing what was due at clock time t it publishes a cotrack_msgs/Ready on
// rt/<prefix>I/cotrack/ready — done through t, nothing due before `until` (its next command,
// sample or gather deadline), and how many cmd_vel it has sent. While it gathers the
// broadcasts of a sample it holds that answer back, so the clock stands at t_k until the
// messages are in: the latch then has no lag at all in sim time. The hold lasts at most
// `lockstep_hold_s` of wall time (a message lost on the way), and never waits for a message
// the seeded receive-step channel has already dropped or delayed, nor for a neighbour
// already silent for `runtime.stale_after`.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/control_threads.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/node_core.hpp"
#include "cotrack/runtime/quantile.hpp"  // the report's p50 and p99
#include "cotrack/runtime/ros_bindings.hpp"

namespace cotrack::runtime {

struct NodeProcessOptions {
  std::vector<int> robots;  ///< the robots this process hosts (ids 1..N, increasing), one or more
  ClockSource clock = ClockSource::system;
  CmdVelType cmd_vel = CmdVelType::twist;
  std::string robot_prefix = "robot";
  /// Every robot's binding (remappings applied); none: resolved from the scenario with
  /// robot_prefix and cmd_vel as the command line's defaults.
  std::optional<RosBindings> bindings;
  /// Odometry origins given (a restarted node's, `--odom-origin`): robot → world pose of its odom frame.
  std::vector<std::pair<int, Pose>> odom_origins;
  NodeOptions core;                  ///< command rate, receive-step loss
  std::optional<double> duration_s;  ///< stop once the fleet's clock passes it
  double origin_wait_s = 30.0;       ///< give up (exit 1) without an origin
  double lockstep_hold_s = 0.5;      ///< sim time: the longest wall time a gather holds the clock
  double connect_wait_s = 10.0;      ///< the longest wait for its neighbours and base to be discovered
  ControlThreadOptions control;      ///< control threads, their slice, SCHED_FIFO
};

struct NodeProcessReport {
  int robot = 0;
  bool origin_missing = false;
  double clock_offset_s = 0.0;   ///< mean (arrival − send stamp) of the broadcasts heard
  std::uint64_t offset_samples = 0;
  std::uint64_t ready_sent = 0;   ///< sim time: Ready messages published
  std::uint64_t holds_expired = 0;  ///< sim time: gathers that held the clock for lockstep_hold_s
  std::vector<NodeEvent> events;    ///< what it logged, in order
  /// Writers found foreign on the broadcasts it reads (runtime/foreign_writers.hpp), and their
  /// samples dropped under runtime.accept_foreign: false.
  std::uint64_t foreign_writers = 0;
  std::uint64_t refused_foreign = 0;
  bool realtime = false;            ///< every control thread ran under SCHED_FIFO (rt_priority granted)
  std::size_t control_threads = 1;  ///< the threads that took this host's turns
  double sched_slice_s = 0.0;       ///< the slice every control thread got (0: the kernel's default)
  std::uint64_t pose_wrong_frame = 0;     ///< pose messages refused: frame_id not the binding's pose.frame
  std::uint64_t pose_without_origin = 0;  ///< odometry unused: after t_0 with no odometry origin known
  std::optional<Pose> odom_origin;        ///< the world pose of its odometry frame, once known
  NodeStats stats;
};

/// Runs until stop_requested() or the duration; `log` receives one line per event. One report
/// per hosted robot, in the order of options.robots.
std::vector<NodeProcessReport> run_nodes(const Participant& participant, const Scenario& scenario,
                                         const NodeProcessOptions& options, void (*log)(const std::string&) = nullptr);

/// A node's cmd_vel rate must lie in (0, 10000] Hz: InputError ("--rate") otherwise.
void check_command_rate(double hz);

/// "1-3,5": increasing robot ids, runs of consecutive ones as ranges.
std::string robot_list_text(const std::vector<int>& robots);

}  // namespace cotrack::runtime
