#pragma once
// `cotrack launch`'s plan: which processes start, in what order, with which arguments and
// environment, and which faults it injects — a plain value, computed by a pure function of
// the scenario and the options (plan_launch), so that what a launch will do is tested
// without starting anything. runtime/launch.hpp carries a plan out.
//
// The processes, in start order: the plant (unless no_plant), the node processes (one per
// robot, or one per nodes_per_process consecutive robots), then the leader, which starts
// only once every other process is ready (runtime/launch.hpp) because it fixes t = 0.
// Every process reads the same scenario (its file and --set overrides), joins the same
// domain, and follows the same clock (--sim-time). A later caller adds per-process
// arguments or environment (a ROS 2 remapping, a security enclave, a recorder) by editing
// the plan's PlannedProcess before it is carried out.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cotrack/runtime/control_threads.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

/// What `cotrack launch` was asked (its options, before any check).
struct LaunchOptions {
  std::string scenario_path;               ///< empty: the paper's example
  std::vector<std::string> scenario_sets;  ///< --set KEY=VALUE, in order
  std::uint32_t domain = 0;
  std::string robot_prefix = "robot";
  std::string ros_distro = "jazzy";  ///< --ros-distro, given to every process (runtime/ros_graph.hpp)
  double duration_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN: simulation.t_final
  bool sim_time = false;
  bool no_plant = false;
  std::string cmd_vel = "twist";
  double rate_hz = 50.0;  ///< each node's cmd_vel rate
  double loss = 0.0;      ///< each node's receive-step loss
  std::uint64_t seed = 0;
  double clock_timeout_s = 5.0;
  double real_time_factor = 1.0;
  bool paced = false;
  double ready_wait_s = 30.0;  ///< the longest wall time a process may take to become ready
  ControlThreadOptions control;  ///< each node's and the leader's control threads
  /// Robots hosted by one node process; 0 (the default): chosen from usable_cores
  /// (choose_layout below).
  int nodes_per_process = 0;
  /// The cores the launch may use (its affinity mask; the app fills it in): what the automatic
  /// layout is chosen from. 0: unknown, taken as 1.
  std::size_t usable_cores = 0;
  std::optional<double> odom_lead_s;  ///< the plant's --odom-lead (its default when absent)
  std::vector<std::string> kill_nodes, restart_nodes;  ///< ROBOT@T
  std::string mcap_path;  ///< --mcap FILE: every topic recorded (runtime/mcap_recorder.hpp); empty: none
  /// --view PORT: the fleet served live over the Foxglove WebSocket protocol during the launch
  /// (runtime/live_bridge.hpp); -1: not. 0: a port the system picks.
  int view_port = -1;
  std::string view_address = "127.0.0.1";
  std::string view_scenario_json;  ///< the scenario as the viewer draws it, for /cotrack/fleet
  /// On the system clock, the CPU wake-up latency the launch asks for while the fleet runs
  /// (runtime/cpu_latency.hpp); nullopt: none asked. Never asked under sim time.
  std::optional<int> cpu_latency_us = 0;
  /// DDS Security (docs/security.md): each process is given `--enclave` with its enclave
  /// (runtime/security/policy.hpp: /cotrack/plant, /cotrack/<ns> or its host's, /cotrack/leader);
  /// the ROS_SECURITY_* variables reach it with the launch's environment.
  bool pass_enclaves = false;
  ParticipantSecurity security;           ///< the launch's own participant (/cotrack/launch)
  ParticipantSecurity recorder_security;  ///< --mcap's recorder (/cotrack/recorder)
  /// --prefix ROLE=COMMAND: run ROLE's processes under COMMAND, as ROS 2 launch's `prefix`
  /// (parse_process_prefix below). Later entries win for a process more than one names.
  std::vector<std::string> prefixes;
  /// --exec-at T=COMMAND: run COMMAND once the fleet's clock passes T s (a fault outside the
  /// processes: a link taken down and up again, a delay added).
  std::vector<std::string> exec_at;
};

enum class LaunchRole { plant, node, leader };

/// One process of the plan.
struct PlannedProcess {
  std::string name;  ///< "plant", "node 3", "node 1-5", "leader": in messages and logs
  LaunchRole role = LaunchRole::node;
  std::vector<std::string> args;  ///< after the executable, the subcommand first
  std::vector<std::pair<std::string, std::string>> env;  ///< set in its environment, on top of the launch's
  std::string log;                ///< its output's file name in the logs folder
  int first_robot = 0, last_robot = 0;  ///< node: the robots it hosts (0 otherwise)
  /// Words run before the cotrack executable (--prefix): e.g. {"ip", "netns", "exec", "ns1"}.
  /// The command must exec what follows it in the same process (as `ip netns exec`, `taskset`,
  /// `nice`, `chrt` do), so that the launch's stop and planned faults reach it by its pid.
  std::vector<std::string> prefix;
};

/// One --prefix: the processes it names and the command's words.
///   plant | leader | nodes (every node process) | node:I (the node process hosting robot I)
struct ProcessPrefix {
  enum class Target { plant, leader, nodes, robot } target = Target::nodes;
  int robot = 0;  ///< Target::robot
  std::vector<std::string> command;
};
/// "plant=ip netns exec ns1" → {plant, {"ip", "netns", "exec", "ns1"}}: the command is split
/// at blanks (no shell: no quotes, no variables). InputError ("--prefix") for an unknown role,
/// a robot outside 1..num_robots, or an empty command.
ProcessPrefix parse_process_prefix(const std::string& text, int num_robots);

/// A planned fault: robot's node killed (or restarted) once the fleet's clock passes t_s.
struct PlannedFault {
  int robot = 0;
  double t_s = 0.0;
  bool restart = false;
  std::size_t process = 0;  ///< the index of its node process in LaunchPlan::processes
};

/// A command the launch runs once the fleet's clock passes t_s (--exec-at), and waits for.
struct PlannedCommand {
  double t_s = 0.0;
  std::vector<std::string> argv;  ///< split at blanks, the first resolved on PATH when it starts
  std::string text;               ///< as given, for messages and the summary
};
/// "8.5=ip link set eth0 down" → {8.5, {"ip", "link", "set", "eth0", "down"}}. InputError
/// ("--exec-at") without '=', for a time that is not seconds ≥ 0, or an empty command.
PlannedCommand parse_exec_at(const std::string& text);

/// How the robots are spread over node processes, and why.
struct NodeLayout {
  int robots_per_process = 1;
  int processes = 0;
  bool automatic = false;
  std::string why;      ///< one sentence, printed by the launch
  std::string warning;  ///< "" or why this layout may fight over the cores
};

/// The layout for `robots` robots. Automatic (nodes_per_process 0): one host per usable core,
/// the robots spread evenly in consecutive blocks, as a ROS 2 component container hosts several
/// nodes — on one machine, twenty processes waking at each t_k on two cores fight over them
/// (docs/runtime.md, "One machine, many robots") — except with faults on purpose, which need one
/// robot per process (a killed node takes its process's other robots with it), and under DDS
/// Security (pass_enclaves), where each robot's node keeps its own enclave and least privilege.
/// A given number is kept, with a warning when it makes more node processes than there are cores.
NodeLayout choose_layout(int robots, const LaunchOptions& options, bool faults);

struct LaunchPlan {
  double duration_s = 0.0;                ///< seconds of the fleet's clock
  std::string clock;                      ///< "system", "sim", "sim, paced", "sim, lockstep"
  std::optional<double> odom_lead_s;      ///< the plant's lead on the system clock (else none)
  std::vector<PlannedProcess> processes;  ///< in start order, the leader last
  std::vector<PlannedFault> faults;       ///< by time
  std::vector<PlannedCommand> commands;   ///< --exec-at, by time (equal times: as given)
  std::size_t node_processes = 0;
  NodeLayout layout;

  /// The index of the node process hosting `robot` (1..N).
  std::size_t process_of_robot(int robot) const;
  /// The leader's index (the last process).
  std::size_t leader() const { return processes.size() - 1; }
};

/// The plan for `scenario` (as loaded from options.scenario_path with its sets), its logs and
/// reports in `logs`. InputError naming the option when the options cannot work.
LaunchPlan plan_launch(const Scenario& scenario, const LaunchOptions& options, const std::filesystem::path& logs);

/// The control threads' options on a child's command line.
std::vector<std::string> control_thread_argv(const ControlThreadOptions& o);

}  // namespace cotrack::runtime
