// `cotrack plant`: simulated bases that follow cmd_vel and publish odometry over DDS.

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "commands.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/plant.hpp"
#include "cotrack/runtime/stop.hpp"
#include "cotrack/runtime/security/policy.hpp"
#include "dds_args.hpp"

namespace cotrack::cli {
namespace {

struct PlantArgs {
  ScenarioArgs scenario;
  DdsArgs dds;
  std::string robots;
  double rate = 100.0;
  double odom_lead = 0.001;
  bool sim_time = false;
  double clock_step = 0.001;
  double real_time_factor = 1.0;
  bool lockstep = false;
  double lockstep_timeout = 2.0;
  double startup_timeout = 30.0;
  std::uint32_t odom_readers = 0;
  std::string cmd_vel = "twist";
  double cmd_vel_timeout = runtime::kDiffDriveCmdVelTimeoutS;
  double duration = std::numeric_limits<double>::quiet_NaN();  // NaN: not given
  std::string report;
};

// Its events (a node left behind, a foreign writer on cmd_vel) on stderr, one line each.
void print_line(const std::string& line) {
  fmt::print(stderr, "{}\n", line);
  std::fflush(stderr);
}

int run(const PlantArgs& a) {
  const Scenario scenario = load_scenario(a.scenario);
  runtime::PlantOptions o;
  o.robots = runtime::parse_robot_list(a.robots, scenario.num_robots());
  o.odom_rate_hz = a.rate;
  o.odom_lead_s = a.odom_lead;
  o.clock = a.sim_time ? runtime::ClockSource::sim : runtime::ClockSource::system;
  o.clock_step_s = a.clock_step;
  o.real_time_factor = a.real_time_factor;
  o.lockstep = a.lockstep;
  o.lockstep_timeout_s = a.lockstep_timeout;
  o.startup_timeout_s = a.startup_timeout;
  o.odom_readers = a.odom_readers;
  o.cmd_vel = runtime::parse_cmd_vel_type(a.cmd_vel);
  o.robot_prefix = a.dds.robot_prefix;
  o.cmd_vel_timeout_s = a.cmd_vel_timeout;
  if (!std::isnan(a.duration)) o.duration_s = a.duration;
  runtime::validate(o, scenario);
  o.bindings = runtime::resolve_ros_bindings(
      scenario, {a.dds.robot_prefix, o.cmd_vel, runtime::parse_ros_distro(a.dds.ros_distro)});
  const std::uint32_t domain = runtime::resolve_domain_id(a.dds.domain);

  runtime::install_stop_handlers();
  const runtime::Participant participant(domain, o.bindings->distro,
                                         participant_security(a.dds, runtime::security::kPlantEnclave, "cotrack plant"));
  if (participant.secured()) fmt::print("cotrack plant: secured as {}\n", participant.enclave());
  fmt::print("cotrack plant: {} robot(s) of {} on DDS domain {}, cmd_vel as {}, odometry at {} Hz, {}\n",
             o.robots.size(), scenario.name, domain, runtime::cmd_vel_type_name(o.cmd_vel), o.odom_rate_hz,
             !a.sim_time  ? std::string("system clock")
             : a.lockstep ? (o.real_time_factor > 0
                                 ? fmt::format("publishing rt/clock in lockstep with the nodes, at most {}× real time",
                                               o.real_time_factor)
                                 : std::string("publishing rt/clock in lockstep with the nodes, unpaced"))
                          : fmt::format("publishing rt/clock in steps of {} s at {}× real time", o.clock_step_s,
                                        o.real_time_factor));
  std::fflush(stdout);
  const runtime::PlantReport r = runtime::run_plant(participant, scenario, o, print_line);
  fmt::print("cotrack plant: stopped after {:.3f} s: {} commands applied ({} saturated by a drive), {} rejected, {} odometry, "
             "{} clock messages, {} stop(s) for a timed-out command{}\n",
             r.ran_s, r.commands, r.saturated, r.rejected, r.odometry, r.clock, r.timed_out,
             a.lockstep ? fmt::format(", {} answers from the nodes, {} time(s) a node was left behind", r.ready, r.left_behind)
                        : std::string());
  if (r.foreign_writers > 0 || r.refused_foreign > 0)
    fmt::print("cotrack plant: {} foreign writer(s) on cmd_vel, {} of their commands dropped\n", r.foreign_writers,
               r.refused_foreign);
  if (!a.report.empty()) write_json(a.report, runtime::to_json(r));
  return 0;
}

}  // namespace

Action add_plant_command(CLI::App& app) {
  auto args = std::make_shared<PlantArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plant",
      "Simulated bases over DDS that behave like real ones: each robot holds its latest cmd_vel\n"
      "until the next one, moving exactly along the arc of (v, ω), and stops when that command is\n"
      "--cmd-vel-timeout old. It starts at the scenario's initial pose and publishes its odometry at\n"
      "a fixed rate as REP 105 says: nav_msgs/Odometry in <ns>/odom from zero where it booted, child\n"
      "<ns>/base_link, and <ns>/odom → <ns>/base_link on /tf. The scenario's runtime.ros and\n"
      "robots[k].ros bind other topics, types, frames or sources (docs/scenario-format.md).\n\n"
      "Examples:\n"
      "  cotrack plant scenarios/paper.yaml                      # every robot, system clock\n"
      "  cotrack plant scenarios/paper.yaml --robots 1,3-4 --rate 50\n"
      "  cotrack plant scenarios/paper.yaml --sim-time           # also publishes rt/clock\n"
      "  cotrack plant scenarios/paper.yaml --sim-time --lockstep --real-time-factor 0   # as fast as the nodes\n"
      "  cotrack plant my.yaml --cmd-vel twist-stamped --robot-prefix tb3_ --domain 7");
  add_scenario_options(cmd, args->scenario);
  cmd->add_option("--robots", args->robots, "Robots to simulate, e.g. 1,3,5-8 (default: all)")->type_name("LIST");
  cmd->add_option("--rate", args->rate, "Odometry rate, Hz (default 100)")->type_name("HZ");
  cmd->add_option("--odom-lead", args->odom_lead,
                  "System clock: odometry instants this many seconds ahead of the fleet's sampling grid\n"
                  "(default 0.001), so a node's odometry is in before each t_k")
      ->type_name("S");
  cmd->add_flag("--sim-time", args->sim_time,
                "Be the fleet's clock: publish rosgraph_msgs/Clock on rt/clock from 0 in steps of\n"
                "--clock-step, paced by --real-time-factor; odometry is stamped in sim time");
  cmd->add_option("--clock-step", args->clock_step, "Sim time: step of the clock, s (default 0.001)")->type_name("S");
  cmd->add_option("--real-time-factor", args->real_time_factor,
                  "Sim time: sim seconds per wall second (default 1; 0 = as fast as possible, open loop only)")
      ->type_name("R");
  cmd->add_flag("--lockstep", args->lockstep,
                "Sim time: move the clock on from t only once every robot's node has answered that it\n"
                "is done with t (cotrack_msgs/Ready on rt/<prefix>I/cotrack/ready), then straight to the\n"
                "next instant anything is due; --real-time-factor caps the pace (0: none)");
  cmd->add_option("--lockstep-timeout", args->lockstep_timeout,
                  "Lockstep: wall seconds one node may keep the clock waiting before it is left\n"
                  "behind (default 2)")
      ->type_name("S");
  cmd->add_option("--startup-timeout", args->startup_timeout,
                  "Lockstep: wall seconds to wait for each node's first answer (default 30)")
      ->type_name("S");
  cmd->add_option("--odom-readers", args->odom_readers,
                  "Lockstep: before the clock leaves 0, wait until each robot's odometry has this many\n"
                  "subscribers (default 0; cotrack launch asks 2: the node and its recorder)")
      ->type_name("N");
  cmd->add_option("--cmd-vel", args->cmd_vel,
                  "Type of cmd_vel for robots whose ros.cmd_vel.type the scenario does not set: twist\n"
                  "(geometry_msgs/Twist: TurtleBot3's own node on Humble; default) or twist-stamped\n"
                  "(geometry_msgs/TwistStamped: ros2_control's diff_drive_controller on Humble and Jazzy,\n"
                  "Jazzy's TurtleBot3 and Nav2)")
      ->type_name("TYPE");
  cmd->add_option("--cmd-vel-timeout", args->cmd_vel_timeout,
                  "A base whose last command is this many seconds old stops, as diff_drive_controller's\n"
                  "cmd_vel_timeout (default 0.5; 0: hold a command until the next)")
      ->type_name("S");
  cmd->add_option("--duration", args->duration, "Stop after S seconds of its clock (default: until stopped)")
      ->type_name("S");
  cmd->add_option("--report", args->report,
                  "At exit write its counts to this JSON file: commands applied, rejected, saturated, odometry,\n"
                  "foreign_writers (cmd_vel writers that are not the robot's node, docs/security.md) and\n"
                  "refused_foreign (their commands dropped under runtime.accept_foreign: false)")
      ->type_name("FILE");
  add_dds_options(cmd, args->dds);
  cmd->footer(kDdsFooter);
  return [args] { return run(*args); };
}

}  // namespace cotrack::cli
