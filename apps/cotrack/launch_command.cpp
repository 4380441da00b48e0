// `cotrack launch`: the leader, the plant and one node per robot on this machine, like
// `ros2 launch`; it records the odometry it hears and writes the outputs of `cotrack run`.
// The options only: what starts where is the runtime's launch plan (runtime/launch_plan.hpp),
// carrying it out runtime/launch.hpp (start-up by readiness, supervision, recording, outputs).
//
// Timing: everything runs on the fleet's clock (system, or rt/clock under --sim-time); the
// launch ends when that clock passes --duration or stands still for --clock-timeout seconds
// of wall time. It stops every process it started on exit, on Ctrl-C and when any of them
// fails (runtime/supervisor.hpp: by pid, bounded waits, PR_SET_PDEATHSIG for the case it dies).

#include <fmt/format.h>

#include <filesystem>
#include <limits>
#include <optional>

#include "commands.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/error.hpp"
#include "cotrack/runtime/control_threads.hpp"
#include "cotrack/runtime/cpu_latency.hpp"
#include "cotrack/runtime/launch.hpp"
#include "cotrack/runtime/security/environment.hpp"
#include "cotrack/runtime/security/policy.hpp"
#include "cotrack/view/run_catalog.hpp"
#include "control_thread_args.hpp"
#include "dds_args.hpp"

namespace cotrack::cli {
namespace {

namespace fs = std::filesystem;

struct LaunchArgs {
  ScenarioArgs scenario;
  DdsArgs dds;
  std::string out;
  double duration = std::numeric_limits<double>::quiet_NaN();
  bool sim_time = false;
  bool no_plant = false;
  std::string cmd_vel = "twist";
  double rate = 50.0;
  double loss = 0.0;
  std::uint64_t seed = 0;
  double clock_timeout = 5.0;
  double real_time_factor = 1.0;
  bool paced = false;
  double ready_wait = 30.0;  // the longest wall time a process may take to be ready
  ControlThreadArgs control;        // each node's and the leader's control threads
  std::string nodes_per_process = "auto";  // robots' controllers hosted by one node process
  std::optional<double> odom_lead;  // the plant's --odom-lead (its default when absent)
  std::vector<std::string> kill_nodes, restart_nodes;  // ROBOT@T
  std::vector<std::string> prefixes;  // --prefix ROLE=COMMAND
  std::vector<std::string> exec_at;   // --exec-at T=COMMAND
  std::string mcap;                 // --mcap FILE: every topic as it went over DDS
  int view = -1;                    // --view PORT: served live (Foxglove WebSocket) during the launch
  std::string cpu_latency = "0";    // --cpu-latency US|off: the PM QoS request on the system clock
};

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the cotrack executable (/proc/self/exe)");
  return p.string();
}

/// --nodes-per-process: "auto" → 0, else a whole number ≥ 1.
int parse_nodes_per_process(const std::string& text) {
  if (text == "auto") return 0;
  std::size_t used = 0;
  int m = 0;
  try {
    m = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || m < 1)
    throw InputError({"--nodes-per-process", 0, ""}, "expected auto or a number of robots per node process, 1 or more, got '" + text + "'");
  return m;
}

/// The options as the runtime's launch takes them (runtime/launch_plan.hpp), which checks them.
runtime::LaunchOptions launch_options(const LaunchArgs& a) {
  runtime::LaunchOptions o;
  o.scenario_path = a.scenario.path;
  o.scenario_sets = a.scenario.sets;
  o.domain = runtime::resolve_domain_id(a.dds.domain);
  o.robot_prefix = a.dds.robot_prefix;
  o.ros_distro = a.dds.ros_distro;
  o.duration_s = a.duration;
  o.sim_time = a.sim_time;
  o.no_plant = a.no_plant;
  o.cmd_vel = a.cmd_vel;
  o.rate_hz = a.rate;
  o.loss = a.loss;
  o.seed = a.seed;
  o.clock_timeout_s = a.clock_timeout;
  o.real_time_factor = a.real_time_factor;
  o.paced = a.paced;
  o.ready_wait_s = a.ready_wait;
  o.control = a.control.options();
  o.nodes_per_process = parse_nodes_per_process(a.nodes_per_process);
  o.usable_cores = runtime::allowed_cores().size();
  o.odom_lead_s = a.odom_lead;
  o.kill_nodes = a.kill_nodes;
  o.restart_nodes = a.restart_nodes;
  o.prefixes = a.prefixes;
  o.exec_at = a.exec_at;
  o.mcap_path = a.mcap;
  if (a.view < -1 || a.view > 65535) throw InputError({"--view", 0, ""}, "expected a port 0..65535");
  o.view_port = a.view;
  o.cpu_latency_us = runtime::parse_cpu_latency(a.cpu_latency);
  // DDS Security (docs/security.md): the launch's own enclave, the recorder's, and each
  // process told its own; under Enforce every enclave is checked before anything starts.
  o.security = participant_security(a.dds, runtime::security::kLaunchEnclave, "cotrack launch");
  if (runtime::security::security_enabled()) {
    o.pass_enclaves = true;
    // --mcap's recorder is a second participant of this process: Cyclone 0.10.2 holds it to
    // the first one's identity (tests/runtime/security_test.cpp), so it has the launch's.
    o.recorder_security = o.security;
  }
  return o;
}

/// Under ROS_SECURITY_STRATEGY=Enforce, InputError naming the first missing file of any
/// process's enclave (before anything starts); Permissive processes say so themselves.
void check_enclaves(const Scenario& s, const runtime::LaunchOptions& o) {
  if (!o.pass_enclaves) return;
  const runtime::LaunchPlan plan = runtime::plan_launch(s, o, "logs");
  for (const runtime::PlannedProcess& p : plan.processes)
    for (std::size_t i = 0; i + 1 < p.args.size(); ++i)
      if (p.args[i] == "--enclave") (void)runtime::security::resolve_security(p.args[i + 1], p.args[i + 1]);
}

int run(const LaunchArgs& a) {
  const Scenario s = load_scenario(a.scenario);
  refuse_continuous_with_imperfections(s);
  refuse_off_network_laws(s, "launch");
  if (a.out.empty()) throw InputError({"--out", 0, ""}, "an output folder is required");
  const runtime::LaunchConsole console{[](const std::string& line) {
                                         fmt::print("{}\n", line);
                                         std::fflush(stdout);
                                       },
                                       [](const std::string& line) { fmt::print(stderr, "{}\n", line); }};
  runtime::LaunchOptions o = launch_options(a);
  if (o.view_port >= 0) o.view_scenario_json = view::scenario_view_json(s).dump();
  check_enclaves(s, o);
  return runtime::run_launch(s, o, a.out, self_exe(), console);
}

}  // namespace

Action add_launch_command(CLI::App& app) {
  auto args = std::make_shared<LaunchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "launch",
      "Start the leader, the plant (simulated bases) and one node per robot on this machine, record\n"
      "the odometry and write trajectory.csv, errors.csv (the formats of `cotrack run`) and\n"
      "summary.json (final error, deviation from `cotrack run`, messages, odom→cmd_vel latency,\n"
      "sampling jitter). Every process is stopped on exit, on Ctrl-C and when one fails.\n\n"
      "Under --sim-time the plant is the clock and moves it in lockstep with the nodes: it goes on\n"
      "from t only once every node has done what was due at t (cotrack plant --lockstep), so the\n"
      "run does not depend on the machine's speed.\n\n"
      "Examples:\n"
      "  cotrack launch scenarios/paper.yaml --out out/net --sim-time --duration 30\n"
      "  cotrack launch scenarios/paper.yaml --out out/fast --sim-time --real-time-factor 0   # unpaced\n"
      "  cotrack launch scenarios/paper.yaml --out out/rt --duration 20 --rate 100\n"
      "  cotrack launch tb3.yaml --out out/lab --no-plant --robot-prefix tb3_   # real bases' odometry");
  add_scenario_options(cmd, args->scenario);
  cmd->add_option("--out", args->out, "Output folder (required)")->required()->type_name("DIR");
  cmd->add_option("--duration", args->duration, "Seconds of the fleet's clock (default: simulation.t_final)")
      ->type_name("S");
  cmd->add_flag("--sim-time", args->sim_time, "Every process follows rt/clock; the plant publishes it");
  cmd->add_flag("--no-plant", args->no_plant, "Odometry comes from real robots or another simulator");
  cmd->add_option("--cmd-vel", args->cmd_vel, "twist (default) or twist-stamped")->type_name("TYPE");
  cmd->add_option("--rate", args->rate, "Each node's cmd_vel rate in Hz (default 50)")->type_name("HZ");
  cmd->add_option("--nodes-per-process", args->nodes_per_process,
                  "Host M consecutive robots' controllers in each node process. auto (default): one\n"
                  "process per usable core, the robots spread evenly (one per robot with --kill-node or\n"
                  "--restart-node); the launch prints the layout and why. 1: one process per robot, as\n"
                  "on a real fleet. Fewer processes wake at each t_k on a machine shared by many robots\n"
                  "(docs/runtime.md, \"One machine, many robots\"); each robot keeps its own controller,\n"
                  "topics and report")
      ->type_name("auto|M");
  cmd->add_option("--odom-lead", args->odom_lead,
                  "System clock: the plant's odometry this many seconds before each t_k (default\n"
                  "min(half an odometry period, a quarter of a command period): 5 ms at 50 Hz, midway\n"
                  "between the sampling instants; see docs/runtime.md, \"Jitter\")")
      ->type_name("S");
  add_control_thread_options(cmd, args->control, "each node's and the leader's ", "the sample");
  cmd->add_option("--loss", args->loss, "Fraction of broadcasts each node drops on receipt, seeded (default 0)")
      ->type_name("P");
  cmd->add_option("--seed", args->seed, "Seed of --loss")->type_name("S");
  cmd->add_option("--clock-timeout", args->clock_timeout,
                  "End when the fleet's clock stands still this many wall seconds (default 5)")
      ->type_name("S");
  cmd->add_option("--ready-wait", args->ready_wait,
                  "The longest wall time each process may take to be ready before the launch gives up\n"
                  "naming it (default 30)")
      ->type_name("S");
  cmd->add_option("--cpu-latency", args->cpu_latency,
                  "On the system clock, hold a PM QoS request (/dev/cpu_dma_latency) for CPU wake-ups\n"
                  "within US µs while the fleet runs (default 0: idle CPUs poll instead of sleeping,\n"
                  "which costs power and buys wake-ups on time; docs/runtime.md, \"A machine that\n"
                  "sleeps\"); off: the machine's own idle states. Needs write access to the device\n"
                  "(root); without it the run goes on and says so")
      ->type_name("US|off");
  cmd->add_option("--real-time-factor", args->real_time_factor,
                  "Sim time: at most this many sim seconds per wall second (default 1; 0: as fast as\n"
                  "the nodes answer the clock, lockstep only)")
      ->type_name("F");
  cmd->add_flag("--paced", args->paced,
                "Sim time: the plant steps its clock by wall time (1 ms steps at --real-time-factor)\n"
                "instead of in lockstep with the nodes; a node that answers late then acts late");
  cmd->add_option("--kill-node", args->kill_nodes,
                  "A planned fault: SIGKILL robot I's node once the fleet's clock passes T s\n"
                  "(repeatable), e.g. --kill-node 3@10")
      ->type_name("I@T");
  cmd->add_option("--restart-node", args->restart_nodes,
                  "Start a killed node again at T s (repeatable), e.g. --restart-node 3@15")
      ->type_name("I@T");
  cmd->add_option("--prefix", args->prefixes,
                  "Run a role's processes under a command, as ROS 2 launch's prefix (repeatable; the\n"
                  "later wins): ROLE is plant, leader, nodes or node:I (the process hosting robot I);\n"
                  "COMMAND is split at blanks, no shell, and must exec what follows it (ip netns exec,\n"
                  "taskset, nice, chrt), e.g. --prefix 'node:3=ip netns exec lab3' --prefix\n"
                  "'plant=taskset -c 1' (docs/deploy.md)")
      ->type_name("ROLE=COMMAND");
  cmd->add_option("--exec-at", args->exec_at,
                  "Run COMMAND once the fleet's clock passes T s and wait for it (at most 10 s; output in\n"
                  "logs/exec-at.log; status in summary.json's launch.commands), e.g. a partition:\n"
                  "--exec-at '8=ip -n hub link set v3 down' --exec-at '10=ip -n hub link set v3 up'\n"
                  "(repeatable; split at blanks, no shell; docs/deploy.md)")
      ->type_name("T=COMMAND");
  cmd->add_option("--mcap", args->mcap,
                  "Also record every topic of the fleet as it goes over DDS (odometry, cmd_vel, broadcasts,\n"
                  "the leader, the origin; /clock under --sim-time) into an MCAP file for Foxglove or\n"
                  "`ros2 bag` (docs/recording.md)")
      ->type_name("FILE");
  cmd->add_option("--view", args->view,
                  "Serve the fleet live on this port while it runs, over the Foxglove WebSocket protocol\n"
                  "(foxglove.websocket.v1, 127.0.0.1 only; 8765 is Foxglove's usual port, 0 lets the system\n"
                  "pick): every topic as cdr with ros2msg schemas, as ROS 2's foxglove_bridge, plus the\n"
                  "formation errors and the monitor's alarms as JSON. Connect Foxglove or Lichtblick\n"
                  "(Open connection, Foxglove WebSocket, ws://127.0.0.1:PORT) or `cotrack view --live`'s page\n"
                  "(docs/viewer.md, \"Live\")")
      ->type_name("PORT");
  add_dds_options(cmd, args->dds);
  cmd->footer(kDdsFooter);
  return [args] { return run(*args); };
}

}  // namespace cotrack::cli
