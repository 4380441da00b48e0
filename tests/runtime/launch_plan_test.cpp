// The launch plan (runtime/launch_plan.hpp) as a value: which processes, in what order, with
// which arguments, and the faults — computed without starting anything.

#include "cotrack/runtime/launch_plan.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cotrack/error.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack::runtime {
namespace {

using Args = std::vector<std::string>;

LaunchOptions options() {
  LaunchOptions o;
  o.scenario_path = "paper.yaml";
  o.scenario_sets = {"controller.kv=2"};
  o.domain = 77;
  o.nodes_per_process = 1;  // one process per robot (the automatic layout: below)
  return o;
}

TEST(LaunchPlan, ThePlantTheNodesInRobotOrderThenTheLeaderEachWithItsArguments) {
  const Scenario s = testing::paper_scenario(Law::sampled);  // 4 robots
  const LaunchPlan plan = plan_launch(s, options(), "L");
  ASSERT_EQ(plan.processes.size(), 6u);
  EXPECT_EQ(plan.duration_s, s.simulation.t_final_s);
  EXPECT_EQ(plan.clock, "system");
  EXPECT_EQ(plan.node_processes, 4u);
  // On the system clock the plant leads by half an odometry period at 50 Hz commands: 5 ms.
  ASSERT_TRUE(plan.odom_lead_s.has_value());
  EXPECT_DOUBLE_EQ(*plan.odom_lead_s, 0.005);
  const PlannedProcess& plant = plan.processes[0];
  EXPECT_EQ(plant.name, "plant");
  EXPECT_EQ(plant.role, LaunchRole::plant);
  EXPECT_EQ(plant.log, "plant.log");
  EXPECT_EQ(plant.args, (Args{"plant", "paper.yaml", "--set", "controller.kv=2", "--domain", "77", "--ros-distro", "jazzy", "--cmd-vel", "twist",
                              "--robot-prefix", "robot", "--odom-lead", "0.005", "--report", "L/plant.json"}));
  const Args control{"--rt-priority", "0", "--control-threads", "0", "--sched-slice", "0.0001"};
  for (int i = 1; i <= 4; ++i) {
    const PlannedProcess& node = plan.processes[static_cast<std::size_t>(i)];
    EXPECT_EQ(node.name, "node " + std::to_string(i));
    EXPECT_EQ(node.role, LaunchRole::node);
    EXPECT_EQ(node.first_robot, i);
    EXPECT_EQ(node.last_robot, i);
    EXPECT_EQ(node.log, "node-" + std::to_string(i) + ".log");
    Args expected{"node", "paper.yaml", "--set", "controller.kv=2", "--domain", "77", "--ros-distro", "jazzy", "--robot", std::to_string(i),
                  "--rate", "50", "--cmd-vel", "twist", "--robot-prefix", "robot", "--loss", "0", "--seed", "0",
                  "--report", "L/node-{}.json"};
    expected.insert(expected.end(), control.begin(), control.end());
    EXPECT_EQ(node.args, expected);
    EXPECT_EQ(plan.process_of_robot(i), static_cast<std::size_t>(i));
  }
  EXPECT_EQ(plan.leader(), 5u);
  const PlannedProcess& leader = plan.processes[5];
  EXPECT_EQ(leader.role, LaunchRole::leader);
  Args expected{"leader", "paper.yaml", "--set", "controller.kv=2", "--domain", "77", "--ros-distro", "jazzy", "--subscriber-wait", "30",
                "--odom-readers", "1", "--report", "L/leader.json"};
  expected.insert(expected.end(), control.begin(), control.end());
  EXPECT_EQ(leader.args, expected);
  for (const PlannedProcess& p : plan.processes) EXPECT_TRUE(p.env.empty()) << p.name;
}

TEST(LaunchPlan, SimTimeGoesToEveryProcessAndTheLockstepPlantWaitsForTwoOdometryReaders) {
  const Scenario s = testing::paper_scenario(Law::sampled);
  LaunchOptions o = options();
  o.sim_time = true;
  o.real_time_factor = 0;
  o.duration_s = 5;
  const LaunchPlan plan = plan_launch(s, o, "L");
  EXPECT_EQ(plan.clock, "sim, lockstep");
  EXPECT_EQ(plan.duration_s, 5.0);
  EXPECT_FALSE(plan.odom_lead_s.has_value());
  for (const PlannedProcess& p : plan.processes) EXPECT_EQ(p.args.back(), "--sim-time") << p.name;
  EXPECT_EQ(plan.processes[0].args, (Args{"plant", "paper.yaml", "--set", "controller.kv=2", "--domain", "77", "--ros-distro", "jazzy",
                                          "--cmd-vel", "twist", "--robot-prefix", "robot", "--real-time-factor", "0",
                                          "--lockstep", "--odom-readers", "2", "--report", "L/plant.json", "--sim-time"}));
  o.paced = true;
  o.real_time_factor = 1;
  EXPECT_EQ(plan_launch(s, o, "L").clock, "sim, paced");
  o.no_plant = true;
  const LaunchPlan without = plan_launch(s, o, "L");
  EXPECT_EQ(without.clock, "sim");
  EXPECT_EQ(without.processes.size(), 5u);
  EXPECT_EQ(without.processes.front().name, "node 1");
}

// auto: one host per usable core, the robots spread evenly in consecutive blocks; never more
// hosts than robots; one process per robot when faults are planned; a given number is kept,
// with a warning when it makes more node processes than there are cores.
TEST(LaunchPlan, TheAutomaticLayoutHostsTheRobotsOneProcessPerUsableCore) {
  const Scenario s = testing::paper_scenario(Law::sampled);  // 4 robots
  auto layout = [&](int m, std::size_t cores, bool faults = false) {
    LaunchOptions o = options();
    o.nodes_per_process = m;
    o.usable_cores = cores;
    return choose_layout(s.num_robots(), o, faults);
  };
  const NodeLayout two = layout(0, 2);
  EXPECT_TRUE(two.automatic);
  EXPECT_EQ(two.processes, 2);
  EXPECT_EQ(two.robots_per_process, 2);
  EXPECT_TRUE(two.warning.empty());
  EXPECT_NE(two.why.find("2 usable core(s)"), std::string::npos) << two.why;
  EXPECT_EQ(layout(0, 3).robots_per_process, 2);  // ceil(4/3): hosts of 2 and 2, not 2, 1, 1
  EXPECT_EQ(layout(0, 3).processes, 2);
  EXPECT_EQ(layout(0, 16).processes, 4);  // never more hosts than robots
  EXPECT_EQ(layout(0, 0).processes, 1);   // cores unknown: one
  const NodeLayout faults = layout(0, 2, true);
  EXPECT_EQ(faults.robots_per_process, 1);
  EXPECT_EQ(faults.processes, 4);
  EXPECT_FALSE(faults.warning.empty());
  LaunchOptions secured = options();
  secured.nodes_per_process = 0;
  secured.usable_cores = 2;
  secured.pass_enclaves = true;  // DDS Security: one enclave per robot
  EXPECT_EQ(choose_layout(4, secured, false).processes, 4);
  const NodeLayout given = layout(1, 2);
  EXPECT_FALSE(given.automatic);
  EXPECT_EQ(given.processes, 4);
  EXPECT_NE(given.warning.find("4 node processes on 2 usable core(s)"), std::string::npos) << given.warning;
  EXPECT_TRUE(layout(2, 2).warning.empty());
  // The plan follows it: two node processes of two robots on two cores.
  LaunchOptions o = options();
  o.nodes_per_process = 0;
  o.usable_cores = 2;
  const LaunchPlan plan = plan_launch(s, o, "L");
  ASSERT_EQ(plan.node_processes, 2u);
  EXPECT_EQ(plan.processes[1].name, "node 1-2");
  EXPECT_EQ(plan.processes[2].name, "node 3-4");
  // With a fault on purpose: one per robot.
  o.kill_nodes = {"2@3"};
  EXPECT_EQ(plan_launch(s, o, "L").node_processes, 4u);
}

TEST(LaunchPlan, RobotsHostedThreePerProcessLeaveTheRemainderInTheLast) {
  Scenario s = testing::paper_scenario(Law::sampled);
  LaunchOptions o = options();
  o.nodes_per_process = 3;
  const LaunchPlan plan = plan_launch(s, o, "L");
  ASSERT_EQ(plan.node_processes, 2u);
  EXPECT_EQ(plan.processes[1].name, "node 1-3");
  EXPECT_EQ(plan.processes[1].log, "node-1-3.log");
  EXPECT_EQ(plan.processes[1].args[8], "--robots");
  EXPECT_EQ(plan.processes[1].args[9], "1-3");
  EXPECT_EQ(plan.processes[2].name, "node 4");
  EXPECT_EQ(plan.processes[2].args[8], "--robot");
  EXPECT_EQ(plan.process_of_robot(2), 1u);
  EXPECT_EQ(plan.process_of_robot(4), 2u);
  EXPECT_THROW(plan.process_of_robot(5), std::out_of_range);
}

TEST(LaunchPlan, FaultsAreSortedByTimeAndPointAtTheirNodesProcess) {
  const Scenario s = testing::paper_scenario(Law::sampled);
  LaunchOptions o = options();
  o.kill_nodes = {"3@10", "2@4.5"};
  o.restart_nodes = {"3@15"};
  const LaunchPlan plan = plan_launch(s, o, "L");
  ASSERT_EQ(plan.faults.size(), 3u);
  EXPECT_EQ(plan.faults[0].robot, 2);
  EXPECT_EQ(plan.faults[0].t_s, 4.5);
  EXPECT_FALSE(plan.faults[0].restart);
  EXPECT_EQ(plan.faults[0].process, 2u);  // after the plant and node 1
  EXPECT_EQ(plan.faults[1].robot, 3);
  EXPECT_EQ(plan.faults[2].robot, 3);
  EXPECT_TRUE(plan.faults[2].restart);
  EXPECT_EQ(plan.faults[2].t_s, 15.0);
  EXPECT_EQ(plan.faults[2].process, 3u);
}

/// The option an InputError names.
std::string refused(const Scenario& s, const LaunchOptions& o) {
  try {
    plan_launch(s, o, "L");
  } catch (const InputError& e) {
    return e.where().file;
  }
  return "(accepted)";
}

TEST(LaunchPlan, OptionsThatCannotWorkAreRefusedNamingTheOption) {
  const Scenario s = testing::paper_scenario(Law::sampled);
  auto with = [&](auto change) {
    LaunchOptions o = options();
    change(o);
    return refused(s, o);
  };
  EXPECT_EQ(with([](LaunchOptions&) {}), "(accepted)");
  EXPECT_EQ(with([](LaunchOptions& o) { o.duration_s = -1; }), "--duration");
  EXPECT_EQ(with([](LaunchOptions& o) { o.clock_timeout_s = 0; }), "--clock-timeout");
  EXPECT_EQ(with([](LaunchOptions& o) { o.paced = true; }), "--paced");  // without --sim-time
  EXPECT_EQ(with([](LaunchOptions& o) { o.real_time_factor = 101; }), "--real-time-factor");
  EXPECT_EQ(with([](LaunchOptions& o) { o.cmd_vel = "Twist"; }), "--cmd-vel");
  EXPECT_EQ(with([](LaunchOptions& o) { o.rate_hz = 0; }), "--rate");
  EXPECT_EQ(with([](LaunchOptions& o) { o.nodes_per_process = -1; }), "--nodes-per-process");
  EXPECT_EQ(with([](LaunchOptions& o) { o.ready_wait_s = 0; }), "--ready-wait");
  EXPECT_EQ(with([](LaunchOptions& o) { o.sim_time = true, o.odom_lead_s = 0.002; }), "--odom-lead");
  EXPECT_EQ(with([](LaunchOptions& o) { o.kill_nodes = {"5@1"}; }), "--kill-node");  // robots 1..4
  EXPECT_EQ(with([](LaunchOptions& o) { o.kill_nodes = {"2@x"}; }), "--kill-node");
  EXPECT_EQ(with([](LaunchOptions& o) { o.restart_nodes = {"2@3"}; }), "--restart-node");  // never killed
  EXPECT_EQ(with([](LaunchOptions& o) { o.kill_nodes = {"2@3"}, o.restart_nodes = {"2@1"}; }), "--restart-node");
  EXPECT_EQ(with([](LaunchOptions& o) { o.kill_nodes = {"2@3"}, o.nodes_per_process = 2; }), "--kill-node");
  for (const char* bad : {"plant", "robot=nice", "node:5=nice", "node:0=nice", "node:x=nice", "leader=", "nodes=  "})
    EXPECT_EQ(with([&](LaunchOptions& o) { o.prefixes = {bad}; }), "--prefix") << bad;
  EXPECT_EQ(with([](LaunchOptions& o) { o.no_plant = true, o.prefixes = {"plant=nice"}; }), "--prefix");
  for (const char* bad : {"8", "=true", "x=true", "-1=true", "nan=true", "8s=true", "8=", "8=   "})
    EXPECT_EQ(with([&](LaunchOptions& o) { o.exec_at = {bad}; }), "--exec-at") << bad;
}

// --exec-at commands are run by the fleet's clock: in time order, equal times as given.
TEST(LaunchPlan, CommandsAtTimesAreOrderedByTimeAndSplitAtBlanks) {
  const Scenario s = testing::paper_scenario(Law::sampled);
  LaunchOptions o = options();
  o.exec_at = {"10=ip -n hub link set v3 up", "8=ip -n hub link set v3 down", "10=true", "0.5=  sleep   1 "};
  const LaunchPlan plan = plan_launch(s, o, "L");
  ASSERT_EQ(plan.commands.size(), 4u);
  EXPECT_EQ(plan.commands[0].t_s, 0.5);
  EXPECT_EQ(plan.commands[0].argv, (Args{"sleep", "1"}));
  EXPECT_EQ(plan.commands[1].t_s, 8.0);
  EXPECT_EQ(plan.commands[1].argv, (Args{"ip", "-n", "hub", "link", "set", "v3", "down"}));
  EXPECT_EQ(plan.commands[2].text, "10=ip -n hub link set v3 up");
  EXPECT_EQ(plan.commands[3].argv, Args{"true"});
}

// --prefix puts a command before the cotrack executable of the processes its role names: the
// node process hosting robot I for node:I, every node process for nodes, and the later wins.
TEST(LaunchPlan, PrefixesGoToTheProcessesTheirRoleNamesAndTheLaterWins) {
  const Scenario s = testing::paper_scenario(Law::sampled);
  LaunchOptions o = options();
  o.nodes_per_process = 2;  // node 1-2, node 3-4
  o.prefixes = {"nodes=ip netns exec lab", "node:4=ip  netns exec lab34", "plant=taskset -c 1", "leader=nice -n 5"};
  const LaunchPlan plan = plan_launch(s, o, "L");
  ASSERT_EQ(plan.processes.size(), 4u);
  EXPECT_EQ(plan.processes[0].prefix, (Args{"taskset", "-c", "1"}));
  EXPECT_EQ(plan.processes[1].name, "node 1-2");
  EXPECT_EQ(plan.processes[1].prefix, (Args{"ip", "netns", "exec", "lab"}));
  EXPECT_EQ(plan.processes[2].prefix, (Args{"ip", "netns", "exec", "lab34"}));  // hosts robot 4
  EXPECT_EQ(plan.processes[3].prefix, (Args{"nice", "-n", "5"}));
  o.prefixes = {"node:1=nice"};
  const LaunchPlan one = plan_launch(s, o, "L");
  EXPECT_EQ(one.processes[1].prefix, Args{"nice"});
  EXPECT_TRUE(one.processes[0].prefix.empty() && one.processes[2].prefix.empty() && one.processes[3].prefix.empty());
}

}  // namespace
}  // namespace cotrack::runtime
