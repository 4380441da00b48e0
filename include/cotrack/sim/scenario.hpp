#pragma once
// A scenario: everything needed to simulate one closed loop, as plain data.
//
// Built by the io layer from a YAML file (see docs/scenario-format.md) or directly in code.
// Robots are stored in id order: robots[i-1] has id i, i = 1..N.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cotrack/control/laws.hpp"
#include "cotrack/error.hpp"
#include "cotrack/control/trigger.hpp"
#include "cotrack/graph/digraph.hpp"
#include "cotrack/leader/reference.hpp"
#include "cotrack/model/drive.hpp"
#include "cotrack/model/pose.hpp"
#include "cotrack/sim/imperfections.hpp"

namespace cotrack {

/// A robot's ROS 2 binding as the file writes it (`runtime.ros` for the fleet, `robots[k].ros`
/// per robot; docs/scenario-format.md): every field optional, checked for its own syntax by the
/// reader, resolved per robot — with the command line's defaults and the precedence robot, file,
/// command line — by the runtime (runtime/ros_bindings.hpp), which also refuses what only the
/// whole fleet shows (two robots on one topic).
struct RosBindingSpec {
  std::optional<std::string> ros_namespace;  ///< `namespace`: "tb3_0" or "/fleet/tb3_0"
  std::optional<std::string> cmd_vel_topic;  ///< `cmd_vel.topic`: relative (under the namespace) or /absolute
  std::optional<std::string> cmd_vel_type;   ///< `cmd_vel.type`: "twist" | "twist-stamped"
  std::optional<std::string> pose_source;    ///< `pose.source`: "odom" | "world" | "pose"
  std::optional<std::string> pose_topic;     ///< `pose.topic`, as cmd_vel.topic
  std::optional<std::string> pose_frame;     ///< `pose.frame`: the frame_id its messages must carry
  std::optional<std::string> base_frame;     ///< `base_frame`: the base's body frame
  std::optional<Pose> odom_origin;           ///< `odom_origin`: the world pose of the odometry's origin
  /// Where each key given was written ("namespace", "cmd_vel.topic", "pose.topic", …), for the
  /// errors found on resolution.
  std::vector<std::pair<std::string, SourceLocation>> written_at;
  const SourceLocation* where(const std::string& key) const {
    for (const auto& [k, at] : written_at)
      if (k == key) return &at;
    return nullptr;
  }
};

/// `runtime.ros`: the fleet's defaults, and the ROS 2 distribution.
struct RosFleetSpec {
  std::optional<std::string> distro;  ///< "jazzy" | "humble" (the Gid's size in ROS 2's graph)
  std::optional<SourceLocation> distro_at;
  RosBindingSpec defaults;
};

struct RobotSpec {
  int id = 0;            ///< 1..N
  Pose initial_pose;     ///< world pose at t = 0 (not shifted)
  Offset offset;         ///< formation offset p_i0 (Remark 1)
  /// Its differential-drive base (`robots[k].drive`, else the file's `drive`); none: the
  /// paper's unicycle, whose commands are applied as they are (model/drive.hpp).
  std::optional<DriveSpec> drive;
  /// `robots[k].ros`: its own binding, over runtime.ros (runtime/ros_bindings.hpp).
  RosBindingSpec ros;
};

struct ControllerSpec {
  Law law = Law::sampled;
  Gains gains;
  double period_s = 0.04;  ///< T0 of (cont-000), (K4); ignored by the continuous laws
  KanayamaGains kanayama;  ///< (K2)'s gains (`kx`, `ky`, `ktheta`), used by Kanayama's law only
  TriggerSpec trigger;     ///< `controller.trigger` (control/trigger.hpp); periodic by default
};

struct SimulationSpec {
  double t_final_s = 100.0;
  double output_period_s = 0.04;
  double abs_tolerance = 1e-12;  ///< error control of the integrator (per step, absolute)
  double rel_tolerance = 1e-12;  ///< error control of the integrator (per step, relative)
  /// `simulation.divergence_bound`: a run whose max formation error E exceeds it has diverged
  /// and stops there (sim/divergence.hpp; a state not finite has too).
  double divergence_bound = 1e6;
};

/// `analysis.threshold`: the max formation error E below which a run counts as converged
/// (settling time, "converged" in sweeps and figures, analyze's empirical limit), in E's units,
/// either absolute or relative to the formation's size (analysis/convergence.hpp).
struct ThresholdSpec {
  double absolute = 1e-3;           ///< used unless `relative` is set
  std::optional<double> relative;  ///< `{relative: f}`: f times the formation's size
};

/// Optional settings of `cotrack analyze` (and the threshold of every report).
struct AnalysisSpec {
  std::optional<double> pe_window_s;  ///< T of Assumption 2's PE condition
  ThresholdSpec threshold;
};

/// How a node runs on a real network (`runtime:` in the file; docs/runtime.md).
enum class InitialBranch { nearest_leader, as_is };

struct RuntimeSpec {
  /// How long a node waits after t_k for its in-neighbours' broadcasts of sample k before it
  /// latches; unset: T0/10.
  std::optional<double> gather_s;
  /// A neighbour silent longer than this is left out of the sums; unset: 3·T0.
  std::optional<double> stale_after_s;
  /// Without odometry for this long a node commands zero velocity; unset: 5·T0.
  std::optional<double> odom_timeout_s;
  /// The branch of 2π a node's unwrapped heading starts on: nearest the leader's initial
  /// heading, or the odometry's yaw in (−π, π] as it is.
  InitialBranch initial_branch = InitialBranch::nearest_leader;
  /// `runtime.ros`: the fleet's ROS 2 bindings (runtime/ros_bindings.hpp).
  RosFleetSpec ros;
  /// false: a node and the plant drop the samples of writers they do not expect on the
  /// topics they read (runtime/foreign_writers.hpp); true (default): they only report them.
  bool accept_foreign = true;

  double gather(double period_s) const { return gather_s.value_or(period_s / 10); }
  double stale_after(double period_s) const { return stale_after_s.value_or(3 * period_s); }
  double odom_timeout(double period_s) const { return odom_timeout_s.value_or(5 * period_s); }
};

/// The rectangle [x_min, x_max] × [y_min, y_max] the robots should stay in (`arena`).
struct ArenaSpec {
  double x_min = 0.0, x_max = 0.0;
  double y_min = 0.0, y_max = 0.0;
};

/// What a run reports about the robots' bodies (`safety`, `arena`): reports only, the law
/// has no avoidance and the simulators ignore both.
struct BodiesSpec {
  std::optional<double> safety_radius_m;  ///< each robot a disc of this radius
  std::optional<ArenaSpec> arena;
  bool any() const noexcept { return safety_radius_m.has_value() || arena.has_value(); }
};

struct Scenario {
  std::string name;
  LeaderReference leader;
  std::vector<RobotSpec> robots;
  Digraph graph;
  ControllerSpec controller;
  SimulationSpec simulation;
  AnalysisSpec analysis;
  Imperfections imperfections;  ///< network, sensing, clocks, graph schedule (all off by default)
  std::uint64_t seed = 0;       ///< drives everything random (top-level `seed`)
  std::string source;  ///< where it came from (file name or "<embedded paper scenario>")
  RuntimeSpec runtime;          ///< for `cotrack node` on a real network
  BodiesSpec bodies;            ///< safety radius and arena, reported by `cotrack run`

  int num_robots() const { return static_cast<int>(robots.size()); }
  /// Whether any robot has a differential-drive base.
  bool any_drive() const {
    for (const RobotSpec& r : robots)
      if (r.drive) return true;
    return false;
  }
};

/// "continuous" | "sampled" | "naive-hold" | "kanayama" | "kanayama-sampled" (the file's
/// `law: kanayama` with a period).
const char* law_name(Law law);

}  // namespace cotrack
