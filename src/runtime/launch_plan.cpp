#include "cotrack/runtime/launch_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cotrack/error.hpp"
#include "cotrack/runtime/cmd_vel.hpp"
#include "cotrack/runtime/node_process.hpp"
#include "cotrack/runtime/plant.hpp"
#include "cotrack/runtime/ros_bindings.hpp"
#include "cotrack/runtime/ros_graph.hpp"
#include "cotrack/runtime/security/policy.hpp"

namespace cotrack::runtime {
namespace {

/// "3@10.5" → robot 3 at 10.5 s (InputError naming `option` otherwise).
PlannedFault parse_fault(const std::string& text, const char* option, int num_robots, bool restart) {
  const auto at = text.find('@');
  int robot = 0;
  double t = NAN;
  try {
    std::size_t used = 0;
    if (at != std::string::npos) {
      robot = std::stoi(text.substr(0, at), &used);
      if (used != at) robot = 0;
      const std::string ts = text.substr(at + 1);
      t = std::stod(ts, &used);
      if (used != ts.size()) t = NAN;
    }
  } catch (const std::exception&) {
    robot = 0;
  }
  if (robot < 1 || robot > num_robots || !(t >= 0) || !std::isfinite(t))
    throw InputError({option, 0, ""}, fmt::format("expected ROBOT@SECONDS with a robot in 1..{} and seconds ≥ 0, got '{}'",
                                                  num_robots, text));
  return {robot, t, restart, 0};
}

std::vector<PlannedFault> parse_faults(const LaunchOptions& o, int num_robots) {
  std::vector<PlannedFault> faults;
  for (const std::string& k : o.kill_nodes) faults.push_back(parse_fault(k, "--kill-node", num_robots, false));
  for (const std::string& r : o.restart_nodes) {
    const PlannedFault f = parse_fault(r, "--restart-node", num_robots, true);
    const bool killed_before = std::any_of(faults.begin(), faults.end(), [&](const PlannedFault& k) {
      return !k.restart && k.robot == f.robot && k.t_s < f.t_s;
    });
    if (!killed_before)
      throw InputError({"--restart-node", 0, ""},
                       fmt::format("robot {}'s node is restarted at {} s but not killed before (--kill-node)", f.robot, f.t_s));
    faults.push_back(f);
  }
  std::stable_sort(faults.begin(), faults.end(), [](const PlannedFault& x, const PlannedFault& y) { return x.t_s < y.t_s; });
  return faults;
}

void check(const Scenario& s, const LaunchOptions& o, double duration) {
  if (!(duration > 0) || !std::isfinite(duration)) throw InputError({"--duration", 0, ""}, "expected positive seconds");
  if (!(o.clock_timeout_s > 0)) throw InputError({"--clock-timeout", 0, ""}, "expected positive seconds");
  if (!(o.real_time_factor >= 0) || !(o.real_time_factor <= 100) || (o.paced && o.real_time_factor == 0))
    throw InputError({"--real-time-factor", 0, ""},
                     o.paced ? "expected a factor in (0, 100] for a paced clock"
                             : "expected a factor in [0, 100] (0: as fast as the nodes answer)");
  if (o.paced && !o.sim_time) throw InputError({"--paced", 0, ""}, "a paced clock needs --sim-time");
  parse_cmd_vel_type(o.cmd_vel);
  check_rt_priority(o.control.rt_priority);
  check_control_threads(o.control.threads);
  check_sched_slice(o.control.sched_slice_s);
  check_command_rate(o.rate_hz);
  if (o.odom_lead_s) {
    check_odom_lead(*o.odom_lead_s, PlantOptions{}.odom_rate_hz);
    if (o.sim_time || o.no_plant)
      throw InputError({"--odom-lead", 0, ""}, o.sim_time ? "under --sim-time odometry falls on the clock's instants"
                                                          : "with --no-plant there is no plant to lead");
  }
  if (o.nodes_per_process < 0)
    throw InputError({"--nodes-per-process", 0, ""}, "expected a number of robots per node process, 1 or more, or auto");
  if (!(o.ready_wait_s > 0) || !std::isfinite(o.ready_wait_s))
    throw InputError({"--ready-wait", 0, ""}, "expected positive seconds");
  (void)s;
}

}  // namespace

std::vector<std::string> control_thread_argv(const ControlThreadOptions& o) {
  return {"--rt-priority", std::to_string(o.rt_priority), "--control-threads", std::to_string(o.threads),
          "--sched-slice", fmt::format("{}", o.sched_slice_s)};
}

std::size_t LaunchPlan::process_of_robot(int robot) const {
  for (std::size_t p = 0; p < processes.size(); ++p)
    if (processes[p].role == LaunchRole::node && processes[p].first_robot <= robot && robot <= processes[p].last_robot)
      return p;
  throw std::out_of_range(fmt::format("no node process hosts robot {}", robot));
}

NodeLayout choose_layout(int robots, const LaunchOptions& o, bool faults) {
  NodeLayout l;
  const int cores = static_cast<int>(std::max<std::size_t>(1, o.usable_cores));
  if (o.nodes_per_process > 0) {
    l.robots_per_process = std::min(o.nodes_per_process, std::max(1, robots));
    l.processes = (robots + l.robots_per_process - 1) / l.robots_per_process;
    l.why = fmt::format("{} node process(es) of at most {} robot(s) (--nodes-per-process {})", l.processes,
                        l.robots_per_process, o.nodes_per_process);
    if (l.processes > cores)
      l.warning = fmt::format("{} node processes on {} usable core(s): on the system clock they wake together at "
                              "each t_k and fight over the cores (docs/runtime.md, \"One machine, many robots\"); "
                              "--nodes-per-process auto hosts them one process per core",
                              l.processes, cores);
    return l;
  }
  l.automatic = true;
  if (faults || o.pass_enclaves) {
    l.robots_per_process = 1;
    l.processes = robots;
    l.why = faults ? fmt::format("auto: one node process per robot ({}), as faults on purpose need", robots)
                   : fmt::format("auto: one node process per robot ({}), each under its own enclave (DDS Security: "
                                 "a host of several robots would hold the union of their permissions)",
                                 robots);
    if (l.processes > cores)
      l.warning = fmt::format("{} node processes on {} usable core(s): they wake together at each t_k", l.processes,
                              cores);
    return l;
  }
  const int hosts = std::max(1, std::min(robots, cores));
  l.robots_per_process = (robots + hosts - 1) / hosts;
  l.processes = (robots + l.robots_per_process - 1) / l.robots_per_process;
  l.why = fmt::format("auto: {} robot(s) on {} usable core(s): {} node process(es) of at most {} robot(s), one per core "
                      "(--nodes-per-process 1 for one process per robot)",
                      robots, cores, l.processes, l.robots_per_process);
  return l;
}

LaunchPlan plan_launch(const Scenario& s, const LaunchOptions& o, const std::filesystem::path& logs) {
  LaunchPlan plan;
  plan.duration_s = std::isnan(o.duration_s) ? s.simulation.t_final_s : o.duration_s;
  check(s, o, plan.duration_s);
  // InputError (--ros-distro, --cmd-vel, the scenario's ros keys) before any process starts.
  (void)resolve_ros_bindings(s, {o.robot_prefix, parse_cmd_vel_type(o.cmd_vel), parse_ros_distro(o.ros_distro)});
  const int n = s.num_robots();
  std::vector<PlannedFault> faults = parse_faults(o, n);
  plan.layout = choose_layout(n, o, !faults.empty());
  if (plan.layout.robots_per_process > 1 && !faults.empty())
    throw InputError({o.kill_nodes.empty() ? "--restart-node" : "--kill-node", 0, ""},
                     "a killed node would take the other robots of its process with it: faults need "
                     "--nodes-per-process 1");
  plan.clock = !o.sim_time ? "system" : o.no_plant ? "sim" : o.paced ? "sim, paced" : "sim, lockstep";
  // Odometry between the sampling instants' bursts unless told otherwise (runtime/plant.hpp).
  const double odom_lead_s = o.odom_lead_s.value_or(odom_lead_between_bursts_s(PlantOptions{}.odom_rate_hz, o.rate_hz));
  if (!o.sim_time && !o.no_plant) plan.odom_lead_s = odom_lead_s;

  // What every process is given: the scenario, the domain, the clock.
  std::vector<std::string> scenario;
  if (!o.scenario_path.empty()) scenario.push_back(o.scenario_path);
  for (const std::string& set : o.scenario_sets) scenario.insert(scenario.end(), {"--set", set});
  auto args = [&](std::string command, const std::vector<std::string>& own) {
    std::vector<std::string> v{std::move(command)};
    v.insert(v.end(), scenario.begin(), scenario.end());
    v.insert(v.end(), {"--domain", std::to_string(o.domain), "--ros-distro", o.ros_distro});
    v.insert(v.end(), own.begin(), own.end());
    if (o.sim_time) v.push_back("--sim-time");
    return v;
  };
  const std::vector<std::string> control = control_thread_argv(o.control);

  if (!o.no_plant) {
    std::vector<std::string> v{"--cmd-vel", o.cmd_vel, "--robot-prefix", o.robot_prefix};
    if (o.sim_time) v.insert(v.end(), {"--real-time-factor", fmt::format("{}", o.real_time_factor)});
    if (!o.sim_time) v.insert(v.end(), {"--odom-lead", fmt::format("{}", odom_lead_s)});
    if (o.sim_time && !o.paced) v.insert(v.end(), {"--lockstep", "--odom-readers", "2"});
    v.insert(v.end(), {"--report", (logs / "plant.json").string()});
    if (o.pass_enclaves) v.insert(v.end(), {"--enclave", security::kPlantEnclave});
    plan.processes.push_back({"plant", LaunchRole::plant, args("plant", v), {}, "plant.log", 0, 0});
  }
  // One node process per robot, or per nodes_per_process consecutive robots (a container).
  for (int first = 1; first <= n; first += plan.layout.robots_per_process) {
    const int last = std::min(n, first + plan.layout.robots_per_process - 1);
    const bool alone = first == last;
    const std::string ids = alone ? std::to_string(first) : fmt::format("{}-{}", first, last);
    std::vector<std::string> v{alone ? "--robot" : "--robots", ids, "--rate", fmt::format("{}", o.rate_hz),
                               "--cmd-vel", o.cmd_vel, "--robot-prefix", o.robot_prefix, "--loss",
                               fmt::format("{}", o.loss), "--seed", std::to_string(o.seed), "--report",
                               (logs / "node-{}.json").string()};
    v.insert(v.end(), control.begin(), control.end());
    if (o.pass_enclaves)
      v.insert(v.end(), {"--enclave", security::host_enclave(resolve_ros_bindings(s, {o.robot_prefix}).topics(), first, last)});
    plan.processes.push_back(
        {fmt::format("node {}", ids), LaunchRole::node, args("node", v), {}, fmt::format("node-{}.log", ids), first, last});
    ++plan.node_processes;
  }
  // The leader fixes t = 0 once its pinned nodes and the launch's recorder subscribe to it.
  {
    std::vector<std::string> v{"--subscriber-wait", "30", "--odom-readers", "1", "--report", (logs / "leader.json").string()};
    v.insert(v.end(), control.begin(), control.end());
    if (o.pass_enclaves) v.insert(v.end(), {"--enclave", security::kLeaderEnclave});
    plan.processes.push_back({"leader", LaunchRole::leader, args("leader", v), {}, "leader.log", 0, 0});
  }
  for (PlannedFault& f : faults) f.process = plan.process_of_robot(f.robot);
  plan.faults = std::move(faults);
  for (const std::string& text : o.exec_at) plan.commands.push_back(parse_exec_at(text));
  std::stable_sort(plan.commands.begin(), plan.commands.end(),
                   [](const PlannedCommand& a, const PlannedCommand& b) { return a.t_s < b.t_s; });
  for (const std::string& text : o.prefixes) {
    const ProcessPrefix p = parse_process_prefix(text, n);
    for (PlannedProcess& pp : plan.processes) {
      const bool named = p.target == ProcessPrefix::Target::plant    ? pp.role == LaunchRole::plant
                         : p.target == ProcessPrefix::Target::leader ? pp.role == LaunchRole::leader
                         : p.target == ProcessPrefix::Target::nodes
                             ? pp.role == LaunchRole::node
                             : pp.role == LaunchRole::node && pp.first_robot <= p.robot && p.robot <= pp.last_robot;
      if (named) pp.prefix = p.command;
    }
    if (p.target == ProcessPrefix::Target::plant && o.no_plant)
      throw InputError({"--prefix", 0, ""}, fmt::format("'{}' names the plant, but --no-plant starts none", text));
  }
  return plan;
}

PlannedCommand parse_exec_at(const std::string& text) {
  const std::size_t eq = text.find('=');
  auto bad = [&](const std::string& why) {
    return InputError({"--exec-at", 0, ""}, fmt::format("{} in '{}' (expected SECONDS=COMMAND, e.g. "
                                                        "'8=ip link set eth0 down')", why, text));
  };
  if (eq == std::string::npos) throw bad("no '='");
  PlannedCommand c;
  c.text = text;
  const std::string t = text.substr(0, eq);
  std::size_t used = 0;
  try {
    c.t_s = std::stod(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (t.empty() || used != t.size() || !(c.t_s >= 0) || !std::isfinite(c.t_s)) throw bad(fmt::format("'{}' is not seconds ≥ 0", t));
  std::istringstream words(text.substr(eq + 1));
  for (std::string w; words >> w;) c.argv.push_back(w);
  if (c.argv.empty()) throw bad("an empty command");
  return c;
}

ProcessPrefix parse_process_prefix(const std::string& text, int num_robots) {
  const std::size_t eq = text.find('=');
  const std::string role = text.substr(0, eq);
  auto bad = [&](const std::string& why) {
    return InputError({"--prefix", 0, ""}, fmt::format("{} in '{}' (expected ROLE=COMMAND, ROLE one of plant, leader, "
                                                       "nodes, node:I)", why, text));
  };
  if (eq == std::string::npos) throw bad("no '='");
  ProcessPrefix p;
  if (role == "plant") {
    p.target = ProcessPrefix::Target::plant;
  } else if (role == "leader") {
    p.target = ProcessPrefix::Target::leader;
  } else if (role == "nodes") {
    p.target = ProcessPrefix::Target::nodes;
  } else if (role.rfind("node:", 0) == 0) {
    p.target = ProcessPrefix::Target::robot;
    const std::string id = role.substr(5);
    const bool digits = !id.empty() && id.size() < 10 && std::all_of(id.begin(), id.end(), [](char c) { return c >= '0' && c <= '9'; });
    p.robot = digits ? std::stoi(id) : 0;
    if (p.robot < 1 || p.robot > num_robots) throw bad(fmt::format("no robot '{}' among 1..{}", id, num_robots));
  } else {
    throw bad(fmt::format("unknown role '{}'", role));
  }
  std::istringstream words(text.substr(eq + 1));
  for (std::string w; words >> w;) p.command.push_back(w);
  if (p.command.empty()) throw bad("an empty command");
  return p;
}

}  // namespace cotrack::runtime
