#pragma once
// Simulated bases for robots that have no hardware (`cotrack plant`).
//
// Each base starts at the scenario's initial world pose and holds each velocity command it
// receives on its cmd_vel (rt/<prefix>I/cmd_vel unless its binding says otherwise:
// runtime/ros_bindings.hpp) until the next one, or until that command is cmd_vel_timeout_s old
// (0.5 s, as ros2_control's diff_drive_controller): then it stops. Between commands it moves
// exactly along the arc of (v, ω) (model/arc.hpp). Its pose goes out at a fixed rate as a real
// base's does: by default (REP 105) nav_msgs/Odometry on rt/<prefix>I/odom in <prefix>I/odom,
// which starts from zero where the base booted — at its odometry origin, ros.odom_origin if
// the scenario gives one, else its initial pose — body twist in <prefix>I/base_link, and the
// transform odom → base_link on /tf; `pose.source: world` publishes the world pose in
// "world" (as this plant did before bindings), `pose.source: pose` a geometry_msgs/PoseStamped
// in the world frame, as motion capture.
//
// Real time (ClockSource::system): a command applies from the moment the plant takes it
// (it waits on the command readers, so that is within microseconds of its arrival). Odometry
// goes out at origin − odom_lead_s + m/rate once the leader's origin is heard (before: from the
// plant's start), stamped with that instant and the pose there. With a rate that divides 1/T0
// every sample t_k thus has odometry stamped t_k − lead, in before t_k on loopback: the node
// advances it along its last command by the lead, exactly as long as that command was already
// applied at t_k − lead (below), and the plant's writes do not compete with the nodes waking
// at t_k. `cotrack plant` alone leads by 1 ms; `cotrack launch` by odom_lead_between_bursts_s.
//
// Sim time (ClockSource::sim): the plant *is* the clock. It publishes rosgraph_msgs/Clock on
// rt/clock, and odometry stamped with sim time whenever sim time reaches the next multiple of
// the odom period (before the clock message of that instant, so a process that wakes on the
// clock finds the odometry of that instant already there). A command that arrives while sim
// time stands at t (after the clock message of t, before the plant moves on) applies from t on.
// How the clock moves on:
//
//   paced (default): in fixed steps (clock_step_s, 1 ms), real_time_factor sim seconds per
//     wall second (0 = as fast as possible, for open-loop use). A process that answers the
//     clock within the wall time of one step commands with no sim-time delay; one that is
//     slower acts a step or more late, and by how much depends on the machine's load.
//
//   lockstep: the plant waits for its robots' nodes. Each node answers every clock time it
//     acts at with a cotrack_msgs/Ready (runtime/node_process.hpp): done through t, nothing
//     due before `until`, n cmd_vel sent. The plant moves the clock from t only once every
//     node it waits for has answered past t and all its n commands are applied, then straight
//     to the next instant anything is due: the next odometry, the earliest `until`, or the
//     end. Sim time then does not depend on the machine's speed at all: each command applies
//     exactly from the clock time at which its node computed it, each latch happens at t_k.
//     (real_time_factor > 0 still caps the pace, for viewers.) A node that does not answer
//     within lockstep_timeout_s of wall time (startup_timeout_s before its first answer) is
//     left behind — the clock goes on without it, and the plant says so — until it answers
//     again (a restarted node does, as soon as it follows the clock). The leader is not
//     waited for: a node that gathers the leader's broadcast holds the clock itself.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/model/drive.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

/// One base: a unicycle holding each command until the next, exactly — through its drive's
/// wheel limits when it has one (the scenario's `drive`, model/drive.hpp: the command as the
/// wheels give it, clip or keep-curvature, as `cotrack run` applies it).
/// ros2_control diff_drive_controller's default cmd_vel_timeout: a base without a command for
/// this long stops.
inline constexpr double kDiffDriveCmdVelTimeoutS = 0.5;

class SimulatedBase {
 public:
  /// `cmd_vel_timeout_ns`: a command older than this stops the base (none: held for ever).
  SimulatedBase(const Pose& initial, std::int64_t t_ns, std::optional<DriveSpec> drive = std::nullopt,
                std::optional<std::int64_t> cmd_vel_timeout_ns = std::nullopt)
      : pose_(initial), since_ns_(t_ns), drive_(std::move(drive)), timeout_ns_(cmd_vel_timeout_ns) {}
  /// The pose at t_ns ≥ the last command's time, along the current arc — which ends, standing
  /// still, once the command is cmd_vel_timeout old.
  Pose pose_at(std::int64_t t_ns) const;
  /// From t_ns on (clamped to the last command's time), the base applies u (saturated).
  void command(const Velocity& u, std::int64_t t_ns);
  /// The velocity it applies (after saturation).
  const Velocity& velocity() const noexcept { return u_; }
  /// The velocity it applies at t_ns: zero once the last command has timed out.
  Velocity velocity_at(std::int64_t t_ns) const noexcept { return timed_out(t_ns) ? Velocity{} : u_; }
  bool timed_out(std::int64_t t_ns) const noexcept { return timeout_ns_ && t_ns - since_ns_ >= *timeout_ns_; }
  std::int64_t since_ns() const noexcept { return since_ns_; }
  /// Commands its wheels could not give as asked.
  std::uint64_t saturated() const noexcept { return saturated_; }

 private:
  Pose pose_;             // at since_ns_
  Velocity u_;            // applied since since_ns_
  std::int64_t since_ns_;
  std::optional<DriveSpec> drive_;
  std::optional<std::int64_t> timeout_ns_;
  std::uint64_t saturated_ = 0;
};

struct PlantOptions {
  std::vector<int> robots;           ///< robot ids; empty: every robot of the scenario
  double odom_rate_hz = 100.0;
  double odom_lead_s = 0.001;        ///< system clock: odometry instants this far ahead of the fleet's grid
  ClockSource clock = ClockSource::system;
  double clock_step_s = 0.001;       ///< sim time: the step of rt/clock
  double real_time_factor = 1.0;     ///< sim time: sim seconds per wall second, 0 = unpaced
  bool lockstep = false;             ///< sim time: the clock waits for the nodes' Ready answers
  double lockstep_timeout_s = 2.0;   ///< lockstep: wall time one node may keep the clock waiting
  double startup_timeout_s = 30.0;   ///< lockstep: wall time to wait for a node's first answer
  /// Lockstep: before the clock leaves 0, also wait (within startup_timeout_s) until each
  /// robot's odometry has this many subscribers matched — a recorder such as cotrack launch
  /// counts, so that it does not miss the first instants.
  std::uint32_t odom_readers = 0;
  CmdVelType cmd_vel = CmdVelType::twist;
  std::string robot_prefix = "robot";
  /// Every robot's binding; none: resolved from the scenario with robot_prefix and cmd_vel.
  std::optional<RosBindings> bindings;
  /// A base whose last command is this old stops (0: never), as diff_drive's cmd_vel_timeout.
  double cmd_vel_timeout_s = kDiffDriveCmdVelTimeoutS;
  std::optional<double> duration_s;  ///< stop after this long on its clock (else: on a stop signal)
};

struct PlantReport {
  std::uint64_t commands = 0;          ///< cmd_vel messages applied
  std::uint64_t rejected = 0;          ///< cmd_vel messages dropped (non-finite numbers)
  std::uint64_t saturated = 0;         ///< cmd_vel messages a base's wheels could not give as asked
  std::uint64_t odometry = 0;          ///< odometry messages published
  std::uint64_t clock = 0;             ///< clock messages published (sim time)
  std::uint64_t ready = 0;             ///< lockstep: Ready answers received
  std::uint64_t left_behind = 0;       ///< lockstep: times a node did not answer in time
  std::uint64_t timed_out = 0;         ///< times a base stopped for a command older than cmd_vel_timeout_s
  /// Writers found foreign on the cmd_vel topics it reads (runtime/foreign_writers.hpp: not
  /// the robot's node), and their commands dropped under runtime.accept_foreign: false.
  std::uint64_t foreign_writers = 0;
  std::uint64_t refused_foreign = 0;
  double ran_s = 0.0;                  ///< on its clock
};

/// The report as `cotrack plant --report` writes it (and `cotrack launch` reads back).
nlohmann::ordered_json to_json(const PlantReport& report);

/// Checks the options against the scenario (InputError naming the option).
void validate(const PlantOptions& options, const Scenario& scenario);

/// Runs the bases until the duration passes or stop_requested(); `log` receives one line per
/// event (lockstep: a node left behind, or back).
PlantReport run_plant(const Participant& participant, const Scenario& scenario, const PlantOptions& options,
                      void (*log)(const std::string&) = nullptr);

/// The odometry lead `cotrack launch` gives its plant: the odometry of t_k goes out at
/// t_k − lead with
///
///     lead = min( 1 / (2 · odom_rate),  1 / (4 · command_rate) ).
///
/// - Exactness: the node advances that odometry to t_k along its last command, sent at the
///   previous command instant c ≥ t_k − 1/command_rate (commands fall on the command-rate grid
///   and at the latch). The advance is exact when the base already applied it at t_k − lead,
///   i.e. when the command's latency is at most 1/command_rate − lead: with a quarter period
///   of lead, three quarters of a command period (15 ms at 50 Hz) are left for the latency,
///   against the few ms measured on loopback at p99.
/// - Load: the plant's odometry for every robot (and its deliveries to each node and to the
///   launch's recorder) is a burst of writes; at 100 Hz and a lead of half an odometry period
///   those bursts fall midway between the sampling instants, where the twenty nodes wake,
///   not 1 ms before them (docs/runtime.md, "Jitter").
double odom_lead_between_bursts_s(double odom_rate_hz, double command_rate_hz);

/// An odometry lead must lie in [0, one odometry period): InputError ("--odom-lead") otherwise.
void check_odom_lead(double lead_s, double odom_rate_hz);

}  // namespace cotrack::runtime
