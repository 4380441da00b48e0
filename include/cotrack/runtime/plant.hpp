#pragma once
// Simulated bases for robots that have no hardware (`cotrack plant`).
//
// Each base starts at the scenario's initial world pose and holds each velocity command it
// receives on rt/<prefix>I/cmd_vel until the next one; between commands it moves exactly
// along the arc of (v, ω) (model/arc.hpp). Its odometry goes out on rt/<prefix>I/odom at a
// fixed rate, pose in the world frame ("world"), body twist in "<prefix>I/base_link".
//
// Real time (ClockSource::system): a command applies from the moment the plant takes it
// (it waits on the command readers, so that is within microseconds of its arrival); odometry
// is stamped with the system clock at which its pose is computed.
//
// Sim time (ClockSource::sim): the plant *is* the clock. It advances sim time in fixed steps
// (clock_step_s, 1 ms by default), publishes rosgraph_msgs/Clock on rt/clock after each step
// and odometry stamped with sim time whenever sim time reaches the next multiple of the odom
// period (before the clock message of that instant, so a process that wakes on the clock finds
// the odometry of that instant already there). A command that arrives while sim time stands
// at t (after the clock message of t, before the plant steps on) applies from t on: a process
// that answers the clock within the wall time of one step commands with no sim-time delay. The pace: real_time_factor sim seconds per wall second (1 by
// default; 0 = as fast as possible, for open-loop use — processes that react to the clock
// would fall behind).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/model/pose.hpp"
#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

/// One base: a unicycle holding each command until the next, exactly.
class SimulatedBase {
 public:
  SimulatedBase(const Pose& initial, std::int64_t t_ns) : pose_(initial), since_ns_(t_ns) {}
  /// The pose at t_ns ≥ the last command's time, along the current arc.
  Pose pose_at(std::int64_t t_ns) const;
  /// From t_ns on (clamped to the last command's time), the base applies u.
  void command(const Velocity& u, std::int64_t t_ns);
  const Velocity& velocity() const noexcept { return u_; }
  std::int64_t since_ns() const noexcept { return since_ns_; }

 private:
  Pose pose_;             // at since_ns_
  Velocity u_;            // applied since since_ns_
  std::int64_t since_ns_;
};

struct PlantOptions {
  std::vector<int> robots;           ///< robot ids; empty: every robot of the scenario
  double odom_rate_hz = 100.0;
  ClockSource clock = ClockSource::system;
  double clock_step_s = 0.001;       ///< sim time: the step of rt/clock
  double real_time_factor = 1.0;     ///< sim time: sim seconds per wall second, 0 = unpaced
  CmdVelType cmd_vel = CmdVelType::twist;
  std::string robot_prefix = "robot";
  std::optional<double> duration_s;  ///< stop after this long on its clock (else: on a stop signal)
};

struct PlantReport {
  std::uint64_t commands = 0;          ///< cmd_vel messages applied
  std::uint64_t rejected = 0;          ///< cmd_vel messages dropped (non-finite numbers)
  std::uint64_t odometry = 0;          ///< odometry messages published
  std::uint64_t clock = 0;             ///< clock messages published (sim time)
  double ran_s = 0.0;                  ///< on its clock
};

/// Checks the options against the scenario (InputError naming the option).
void validate(const PlantOptions& options, const Scenario& scenario);

/// Runs the bases until the duration passes or stop_requested().
PlantReport run_plant(const Participant& participant, const Scenario& scenario, const PlantOptions& options);

}  // namespace cotrack::runtime
