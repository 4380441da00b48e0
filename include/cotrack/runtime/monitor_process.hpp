#pragma once
// `cotrack monitor`'s transport: a participant that subscribes to a running fleet — the
// leader's origin (rt/cotrack/origin), the odometry of the leader and of every robot, the
// broadcasts of every sender on the scenario's edges, and rt/clock under sim time — and feeds
// what it hears to a FleetMonitor (runtime/fleet_monitor.hpp), which computes the errors and
// the alarms. It joins ROS 2's graph as /cotrack_monitor (readers only: it never writes to the
// fleet, so the fleet runs as without it).
//
// It waits for a fleet that has not started yet: the origin, the first /clock (sim time) and
// the odometry of every node, at most `wait_s` of wall time; whatever never came is named and
// the run ends with End::never_came. Then it runs until the fleet's clock passes `duration_s`
// (if given), SIGINT/SIGTERM (runtime/stop.hpp), or the clock stands still for
// `clock_timeout_s` of wall time (the fleet stopped).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/fleet_monitor.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

struct MonitorOptions {
  std::uint32_t domain = 0;
  std::string ros_distro = "jazzy";
  std::string robot_prefix = "robot";
  /// cmd_vel's shape; read (rule saturation) only when a robot has a drive.
  CmdVelType cmd_vel = CmdVelType::twist;
  bool sim_time = false;
  std::optional<double> duration_s;  ///< on the fleet's clock since the origin
  double wait_s = 30.0;              ///< wall seconds for the fleet to appear
  double clock_timeout_s = 5.0;      ///< wall seconds the clock may stand still once it ran
};

struct MonitorOutcome {
  enum class End { duration, interrupted, clock_stopped, never_came };
  End end = End::duration;
  std::string missing;        ///< End::never_came: what never came, in words
  double last_clock_s = 0.0;  ///< the fleet's clock when it ended (since the origin)
  std::uint64_t rejected = 0;  ///< samples the readers dropped as invalid
};
const char* end_name(MonitorOutcome::End e) noexcept;

/// Runs the monitor; `on_event` is called for every event as it fires, `info` with progress
/// lines (the fleet heard, its origin).
MonitorOutcome run_monitor(const Scenario& scenario, const MonitorOptions& options, FleetMonitor& monitor,
                           const std::function<void(const MonitorEvent&)>& on_event,
                           const std::function<void(const std::string&)>& info);

}  // namespace cotrack::runtime
