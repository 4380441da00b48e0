// `cotrack node`: robot I's controller over DDS (runtime/node_process.hpp).

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "commands.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/node_process.hpp"
#include "cotrack/runtime/node_report.hpp"
#include "cotrack/runtime/plant.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/runtime/security/policy.hpp"
#include "cotrack/runtime/stop.hpp"
#include "control_thread_args.hpp"
#include "dds_args.hpp"

namespace cotrack::cli {
namespace {

struct NodeArgs {
  ScenarioArgs scenario;
  DdsArgs dds;
  int robot = 0;
  std::string robots;  // --robots LIST: several robots in this process
  bool sim_time = false;
  std::string cmd_vel = "twist";
  double rate = 50.0;
  double duration = std::numeric_limits<double>::quiet_NaN();
  double loss = 0.0;
  std::uint64_t seed = 0;
  std::string report;
  ControlThreadArgs control;
  std::vector<std::string> remaps;        // -r FROM:=TO (after --ros-args, as ROS 2 writes them)
  std::vector<std::string> odom_origins;  // --odom-origin I=x,y,theta
  bool cmd_vel_given = false;
};

void log_line(const std::string& line) {
  fmt::print(stderr, "cotrack node: {}\n", line);
  std::fflush(stderr);
}

/// User + system CPU time of this process so far.
double cpu_seconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

int run(const NodeArgs& a) {
  const Scenario scenario = load_scenario(a.scenario);
  refuse_continuous_with_imperfections(scenario);
  runtime::NodeProcessOptions o;
  o.clock = a.sim_time ? runtime::ClockSource::sim : runtime::ClockSource::system;
  o.cmd_vel = runtime::parse_cmd_vel_type(a.cmd_vel);
  o.robot_prefix = a.dds.robot_prefix;
  runtime::check_command_rate(a.rate);
  // A diff_drive_controller stops a base whose last command is older than its cmd_vel_timeout
  // (0.5 s by default): the commands go out at the rate from t_0 on, so 1/rate must stay below it.
  if (1.0 / a.rate >= runtime::kDiffDriveCmdVelTimeoutS)
    log_line(fmt::format("warning: at {} Hz the commands are {} s apart; a ros2_control diff_drive base stops "
                         "after {} s without one (cmd_vel_timeout)",
                         a.rate, 1.0 / a.rate, runtime::kDiffDriveCmdVelTimeoutS));
  o.core.command_rate_hz = a.rate;
  if (!(a.loss >= 0 && a.loss <= 1)) throw InputError({"--loss", 0, ""}, "expected a probability in [0, 1]");
  if (a.loss > 0) {
    o.core.receive_channel.loss_model = LossModel::bernoulli;
    o.core.receive_channel.loss_probability = a.loss;
  }
  o.core.seed = a.seed;
  o.control = a.control.options();
  if (!std::isnan(a.duration)) {
    if (!(a.duration > 0)) throw InputError({"--duration", 0, ""}, "expected a positive number of seconds");
    o.duration_s = a.duration;
  }
  if (a.robots.empty()) {
    if (a.robot < 1 || a.robot > scenario.num_robots())
      throw InputError({"--robot", 0, ""}, fmt::format("robot {} is not in {} (ids 1..{})", a.robot, scenario.source,
                                                        scenario.num_robots()));
    o.robots = {a.robot};
  } else {
    o.robots = runtime::parse_robot_list(a.robots, scenario.num_robots());
  }
  if (o.robots.size() > 1 && !a.report.empty() && a.report.find("{}") == std::string::npos)
    throw InputError({"--report", 0, ""}, "with several --robots the report's name needs {} for the robot id, "
                                          "e.g. --report node-{}.json");
  refuse_off_network_laws(scenario, "node");
  // The bindings: the scenario's `ros` keys over --robot-prefix and --cmd-vel, then this node's
  // --ros-args remappings (runtime/ros_bindings.hpp).
  o.bindings = runtime::resolve_ros_bindings(
      scenario, {a.dds.robot_prefix, o.cmd_vel, runtime::parse_ros_distro(a.dds.ros_distro)});
  {
    std::vector<std::string> ros_args;
    for (const std::string& r : a.remaps) ros_args.insert(ros_args.end(), {"-r", r});
    for (const std::string& line : runtime::apply_remaps(*o.bindings, o.robots, runtime::parse_ros_args(ros_args)))
      log_line("warning: " + line);
  }
  for (const std::string& text : a.odom_origins) {
    const auto [robot, origin] = runtime::parse_odom_origin(text);
    if (!robot && o.robots.size() != 1)
      throw InputError({"--odom-origin", 0, ""}, "with several robots name the robot: I=x,y,theta");
    const int id = robot.value_or(o.robots.front());
    if (std::find(o.robots.begin(), o.robots.end(), id) == o.robots.end())
      throw InputError({"--odom-origin", 0, ""}, fmt::format("robot {} is not hosted by this node", id));
    o.odom_origins.emplace_back(id, origin);
  }
  const std::uint32_t domain = runtime::resolve_domain_id(a.dds.domain);
  runtime::install_stop_handlers();
  // The enclave by default: the robot's, or its host's for consecutive robots (what
  // `cotrack security init --nodes-per-process` makes); other lists need --enclave.
  const runtime::TopicNames topics = o.bindings->topics();
  const bool consecutive = o.robots.back() - o.robots.front() + 1 == static_cast<int>(o.robots.size());
  if (!consecutive && a.dds.enclave.empty() && runtime::security::security_enabled())
    throw InputError({"--enclave", 0, ""}, "robots " + runtime::robot_list_text(o.robots) +
                                               " are not consecutive: name the enclave of this process");
  const std::string default_enclave =
      consecutive ? runtime::security::host_enclave(topics, o.robots.front(), o.robots.back()) : "/";
  const runtime::Participant participant(domain, o.bindings->distro,
                                         participant_security(a.dds, default_enclave, "cotrack node"));
  log_line(fmt::format("robot {} of {} on DDS domain {}, T0 = {} s, cmd_vel at {} Hz, {} clock{}", runtime::robot_list_text(o.robots),
                       scenario.name, domain, scenario.controller.period_s, a.rate,
                       a.sim_time ? "sim (rt/clock)" : "system",
                       participant.secured() ? ", secured as " + participant.enclave() : ""));
  const std::vector<runtime::NodeProcessReport> reports = runtime::run_nodes(participant, scenario, o, &log_line);
  if (!reports.empty() && reports.front().origin_missing) {
    log_line("no time origin on rt/cotrack/origin (is `cotrack leader` running on this domain?)");
    return 1;
  }
  for (const runtime::NodeProcessReport& r : reports) {
    if (!a.report.empty()) {
      std::string path = a.report;
      if (const auto at = path.find("{}"); at != std::string::npos) path.replace(at, 2, std::to_string(r.robot));
      write_json(path, runtime::to_json(runtime::node_report_of(r, reports.size(), cpu_seconds())));
    }
    log_line(fmt::format("robot {}: stopped after {} samples ({} with every in-neighbour gathered), {} commands",
                         r.robot, r.stats.samples, r.stats.gathered_all, r.stats.commands));
  }
  return 0;
}

}  // namespace

Action add_node_command(CLI::App& app) {
  auto args = std::make_shared<NodeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "node",
      "Robot I's controller over DDS: the law of the simulator (cont-000), one process per robot\n"
      "(or several in one process: --robots).\n"
      "At each t_k = k·T0 after the leader's origin it broadcasts its offset-shifted pose from its\n"
      "odometry (rt/<prefix>I/odom in <prefix>I/odom, REP 105, made a world pose through the odometry's\n"
      "origin; the scenario's runtime.ros and robots[k].ros bind other topics, types and frames:\n"
      "docs/scenario-format.md), gathers its in-neighbours' broadcasts of sample k for at most\n"
      "runtime.gather (default T0/10), latches, and publishes cmd_vel at the command rate with\n"
      "v0(t), omega0(t) evaluated afresh (docs/runtime.md).\n\n"
      "Examples:\n"
      "  cotrack node scenarios/paper.yaml --robot 2                 # system clock, Twist at 50 Hz\n"
      "  cotrack node scenarios/paper.yaml --robot 2 --sim-time --cmd-vel twist-stamped\n"
      "  cotrack node tb3.yaml --robot 1 --robot-prefix tb3_ --domain 30\n"
      "  cotrack node scenarios/chain20.yaml --robots 1-10 --report out/node-{}.json\n"
      "  cotrack node fleet.yaml --robot 1 --ros-args -r cmd_vel:=diff_drive_controller/cmd_vel --");
  add_scenario_options(cmd, args->scenario);
  CLI::Option* one = cmd->add_option("--robot", args->robot, "The robot id I (1..N)")->type_name("I");
  CLI::Option* several =
      cmd->add_option("--robots", args->robots,
                      "Host several robots' controllers in this process, e.g. 1-10 (as a ROS 2 component\n"
                      "container: one participant and thread, each robot its own controller and topics)")
          ->type_name("LIST");
  one->excludes(several);
  several->excludes(one);
  cmd->callback([one, several] {
    if (one->count() == 0 && several->count() == 0) throw CLI::RequiredError("--robot or --robots");
  });
  cmd->add_flag("--sim-time", args->sim_time, "Follow rt/clock (as ROS 2's use_sim_time) instead of the system clock");
  cmd->add_option("--cmd-vel", args->cmd_vel,
                  "geometry_msgs type of cmd_vel for robots whose ros.cmd_vel.type the scenario does not set:\n"
                  "twist (default; TurtleBot3's own node on Humble) or twist-stamped (ros2_control's\n"
                  "diff_drive_controller on Humble and Jazzy, Jazzy's TurtleBot3 and Nav2): stamped with the\n"
                  "fleet clock's now and the base frame")
      ->type_name("TYPE");
  cmd->add_option("-r,--remap", args->remaps,
                  "After --ros-args, as ROS 2 writes it: remap one of this node's base topics, FROM:=TO with\n"
                  "ROS 2's name resolution (FROM as the node names it, relative to the robot's namespace or\n"
                  "absolute, e.g. cmd_vel:=/robot1/diff_drive_controller/cmd_vel); __ns:=/x sets the namespace\n"
                  "its relative names resolve in (one robot). The fleet's broadcasts keep the scenario's names.")
      ->type_name("FROM:=TO");
  cmd->add_option("--odom-origin", args->odom_origins,
                  "The world pose of robot I's odometry frame, I=x,y,theta (metres, radians), instead of\n"
                  "fixing it from the first odometry before t_0: what `cotrack launch` gives a restarted node\n"
                  "(the one its first instance published on /tf_static)")
      ->type_name("I=X,Y,TH");
  cmd->add_option("--rate", args->rate, "cmd_vel rate in Hz (default 50)")->type_name("HZ");
  cmd->add_option("--duration", args->duration, "Stop once the fleet's clock passes S seconds")->type_name("S");
  cmd->add_option("--loss", args->loss,
                  "Drop this fraction of the broadcasts received, seeded, by the simulator's own channel\n"
                  "(for studies and tests; default 0)")
      ->type_name("P");
  cmd->add_option("--seed", args->seed, "Seed of --loss (default 0)")->type_name("S");
  add_control_thread_options(cmd, args->control, "", "the sample");
  cmd->add_option("--report", args->report,
                  "Write the node's counts and timings to this JSON file at exit ({} in the name: the\n"
                  "robot id, one file per robot; needed with several --robots)")
      ->type_name("FILE");
  add_dds_options(cmd, args->dds);
  cmd->footer(kDdsFooter);
  return [args] { return run(*args); };
}

}  // namespace cotrack::cli
