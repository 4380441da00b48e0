#pragma once
// `cotrack monitor`'s transport: a participant that subscribes to a running fleet — the
// leader's origin (rt/cotrack/origin), the odometry of the leader and of every robot as the
// scenario's bindings say (runtime/ros_bindings.hpp: its topic, frame and source; REP 105
// odometry made a world pose through the origin its node publishes on /tf_static, or, heard
// before t_0, fixed as the node fixes it), the
// broadcasts of every sender on the scenario's edges, and rt/clock under sim time — and feeds
// what it hears to a FleetMonitor (runtime/fleet_monitor.hpp), which computes the errors and
// the alarms. It joins ROS 2's graph as /cotrack_monitor (readers only: it never writes to the
// fleet, so the fleet runs as without it).
//
// It waits for a fleet that has not started yet: the origin, the first /clock (sim time) and
// the odometry of every node, at most `wait_s` of wall time; whatever never came is named and
// the run ends with End::never_came.
//
// It also watches who writes on every robot's cmd_vel and on the broadcasts it reads
// (runtime/foreign_writers.hpp, readers of cmd_vel that it never takes from): a writer that is
// not the robot's (or the leader's) own node is the `foreign` rule's event. Then it runs until the fleet's clock passes `duration_s`
// (if given), SIGINT/SIGTERM (runtime/stop.hpp), or the clock stands still for
// `clock_timeout_s` of wall time (the fleet stopped).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/fleet_monitor.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

struct MonitorOptions {
  std::uint32_t domain = 0;
  std::string ros_distro = "jazzy";
  std::string robot_prefix = "robot";
  /// The fleet's cmd_vel type: its writers are watched (rule foreign), and it is read (rule
  /// saturation) when a robot has a drive.
  CmdVelType cmd_vel = CmdVelType::twist;
  bool sim_time = false;
  std::optional<double> duration_s;  ///< on the fleet's clock since the origin
  double wait_s = 30.0;              ///< wall seconds for the fleet to appear
  double clock_timeout_s = 5.0;      ///< wall seconds the clock may stand still once it ran
  ParticipantSecurity security;      ///< DDS Security (enclave /cotrack/monitor by default; docs/security.md)
};

struct MonitorOutcome {
  enum class End { duration, interrupted, clock_stopped, never_came };
  End end = End::duration;
  std::string missing;        ///< End::never_came: what never came, in words
  double last_clock_s = 0.0;  ///< the fleet's clock when it ended (since the origin)
  std::uint64_t rejected = 0;  ///< samples the readers dropped as invalid
  std::uint64_t wrong_frames = 0;  ///< robots' poses refused: frame_id not their binding's pose.frame
};
const char* end_name(MonitorOutcome::End e) noexcept;

/// Runs the monitor; `on_event` is called for every event as it fires, `info` with progress
/// lines (the fleet heard, its origin).
MonitorOutcome run_monitor(const Scenario& scenario, const MonitorOptions& options, FleetMonitor& monitor,
                           const std::function<void(const MonitorEvent&)>& on_event,
                           const std::function<void(const std::string&)>& info);

}  // namespace cotrack::runtime
