// `cotrack launch` end to end on a loopback DDS domain: the leader, the plant and four nodes
// as processes, against the in-process simulation; stopping leaves no process behind.
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

#include "support/loopback_dds.hpp"
#include "support/text_files.hpp"
#include "support/trajectory_files.hpp"

namespace cotrack {
namespace {

namespace fs = std::filesystem;

struct Launched {
  int status = -1;
  std::string log;
  nlohmann::json summary;
};

std::vector<pid_t> child_pids(const std::string& log) {
  std::smatch m;
  std::vector<pid_t> pids;
  if (std::regex_search(log, m, std::regex("pids ([0-9 ]+)\\)"))) {
    std::istringstream in(m[1].str());
    for (pid_t p; in >> p;) pids.push_back(p);
  }
  return pids;
}

/// The processes a launch of the paper's four robots starts by default: the plant, the leader
/// and one node process per usable core, at most one per robot (--nodes-per-process auto; with
/// 2 cores, hosts of robots 1-2 and 3-4).
std::size_t default_processes() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return 0;
  const int hosts = std::clamp(CPU_COUNT(&set), 1, 4);
  const int per_host = (4 + hosts - 1) / hosts;
  return 2 + static_cast<std::size_t>((4 + per_host - 1) / per_host);
}

/// No process with these pids is left (the launch reaped them; the pids are not reused this fast).
void expect_no_orphans(const std::vector<pid_t>& pids, std::size_t started = default_processes()) {
  ASSERT_EQ(pids.size(), started);  // plant, leader and the node processes
  for (pid_t p : pids) {
    errno = 0;
    EXPECT_EQ(::kill(p, 0), -1) << "process " << p << " outlived the launch";
    EXPECT_EQ(errno, ESRCH);
  }
}

Launched launch(const testing::LoopbackDomain& d, const fs::path& out, std::vector<std::string> extra,
                std::chrono::seconds bound) {
  std::vector<std::string> argv{COTRACK_CLI, "launch", "--out", out.string(), "--domain", d.arg()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  testing::ChildProcess p(argv, out.string() + ".log");
  Launched r;
  const std::optional<int> st = p.wait_exit(bound);
  r.status = st ? *st : p.stop();
  r.log = p.log();
  if (fs::exists(out / "summary.json")) r.summary = nlohmann::json::parse(testing::slurp(out / "summary.json"));
  return r;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cotrack-launch-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(dir);
  return dir;
}

using testing::largest_distance;
using testing::positions;

/// The distance between the same node's positions at the last output time of two run folders.
double distance_at_end(const fs::path& a_dir, const fs::path& b_dir) {
  const auto a = positions(a_dir);
  return a.empty() ? HUGE_VAL : largest_distance(a_dir, b_dir, 1e-6 * static_cast<double>(a.rbegin()->first.first));
}

/// `cotrack run --set simulation.t_final=T` plus `sets`, into a scratch folder.
fs::path run_in_process(const std::string& name, double t_final, const std::string& sets) {
  const fs::path out = scratch(name);
  const std::string cmd = std::string(COTRACK_CLI) + " run --set simulation.t_final=" + std::to_string(t_final) + " " +
                          sets + " --out " + out.string() + " > /dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out;
}

/// The real-time claim is conditional on a machine that wakes the nodes on time. In 100 launches
/// (docs/runtime.md, "CI that does not flake") the worst node's sampling jitter p99 had a median
/// of 0.35 ms optimised and 0.78 ms under ASan, and all 100 were within the bound (the worst
/// 18.0 mm); the launches a stalled host spoiled had 3.1–5.9 ms (CI's failure: 5.92 ms). So a
/// launch over the bound whose worst node had a jitter p99 above 2 ms (2.5 times the ASan
/// median) is no evidence either way, and is launched again.
constexpr double kMachineKeptTimeJitterS = 2e-3;

struct RealTimeLaunch {
  Launched r;
  std::string history;  ///< one line per launch taken
};

/// Launches until one is within `bound` or was made on a machine that kept time — at most three
/// launches; the last is returned either way, for the caller's assertions.
RealTimeLaunch launch_on_a_machine_keeping_time(const testing::LoopbackDomain& d, const fs::path& out,
                                               const std::vector<std::string>& extra, double bound) {
  RealTimeLaunch got;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    fs::remove_all(out);
    got.r = launch(d, out, extra, std::chrono::seconds(120));
    if (got.r.status != 0) return got;
    const auto& l = got.r.summary["launch"];
    double jitter = 0.0;
    for (const auto& node : l["nodes"])
      if (node["sample_jitter_p99_s"].is_number()) jitter = std::max(jitter, node["sample_jitter_p99_s"].get<double>());
    const double deviation = l["deviation_from_simulation_m"].get<double>();
    got.history += "launch " + std::to_string(attempt) + ": deviation " + std::to_string(deviation) +
                   " m, worst sampling jitter p99 " + std::to_string(1e3 * jitter) + " ms\n";
    if (deviation < bound || jitter <= kMachineKeptTimeJitterS) return got;
    std::cerr << "the machine did not keep time (jitter p99 " << 1e3 * jitter << " ms > "
              << 1e3 * kMachineKeptTimeJitterS << " ms): launch " << attempt << " is no evidence\n";
  }
  ADD_FAILURE() << "the machine did not keep time in three launches:\n" << got.history;
  return got;
}

/// Every node's report says its gathers never held the lockstep clock to the wall-time limit.
void expect_no_expired_holds(const nlohmann::json& launch) {
  for (const auto& node : launch["nodes"]) EXPECT_EQ(node["holds_expired"].get<int>(), 0) << node.dump();
}

// Under --sim-time the plant moves the clock in lockstep with the nodes (runtime/plant.hpp),
// so the network run does not depend on the machine's speed, and what is left between it and
// `cotrack run` is the bases' command hold (docs/runtime.md): each cmd_vel is held for
// Δ = 1/rate, and with it v0 and ω0 — the naive hold of the paper's Remark after Theorem 3, at
// the grain Δ. At Δ = T0 (25 Hz for the paper's T0 = 0.04 s) the command changes only at the
// latches, and that IS the naive-hold law: the network run must be `cotrack run --set
// controller.law=naive-hold`, to rounding. Below T0 the hold is a perturbation of size O(Δ)
// (a zero-order hold delays what it holds by Δ/2 on average), so the deviation from the
// paper's loop is D(Δ) = D(T0)·Δ/T0 + O(Δ²), D(T0) being the naive hold's own deviation.
TEST(Launch, LockstepFleetIsTheNaiveHoldAtOneCommandPerSampleAndItsDeviationShrinksLikeOneOverTheRate) {
  constexpr double kT0 = 0.04, kHorizon = 30.0;
  const fs::path sampled = run_in_process("sampled", kHorizon, ""),
                 naive = run_in_process("naive", kHorizon, "--set controller.law=naive-hold");
  const double naive_deviation = largest_distance(naive, sampled);
  ASSERT_GT(naive_deviation, 1e-4);  // the Remark's ripple is there to be measured (2.8 mm)

  testing::LoopbackDomain d;
  const fs::path out25 = scratch("rate25"), out100 = scratch("rate100");
  const Launched r25 = launch(d, out25, {"--sim-time", "--duration", "30", "--rate", "25", "--real-time-factor", "0"},
                              std::chrono::seconds(180));
  ASSERT_EQ(r25.status, 0) << r25.log;
  const Launched r100 = launch(d, out100, {"--sim-time", "--duration", "30", "--rate", "100", "--real-time-factor", "0"},
                               std::chrono::seconds(180));
  ASSERT_EQ(r100.status, 0) << r100.log;

  // One command per sample: the naive hold, to rounding. The plant moves each base along exact
  // arcs; the simulator integrates at 1e-12 (its tolerances): 1e-9 m over 30 s is far above
  // that rounding and far below any timing effect (one clock step of 1 ms late ≈ 1e-4 m).
  EXPECT_EQ(r25.summary["launch"]["outputs"].get<int>(), 751);  // t = 0, 0.04, …, 30: none lost
  EXPECT_LT(largest_distance(out25, naive), 1e-9) << r25.log;
  // At 4 commands per sample: a quarter of the naive hold's deviation, to the O(Δ²) term
  // (measured 0.2 %; 10 % allowed).
  const double d25 = r25.summary["launch"]["deviation_from_simulation_m"].get<double>();
  const double d100 = r100.summary["launch"]["deviation_from_simulation_m"].get<double>();
  EXPECT_NEAR(d25, naive_deviation, 1e-9);
  const double predicted = naive_deviation * (1.0 / 100.0) / kT0;
  EXPECT_NEAR(d100, predicted, 0.1 * predicted) << d100 << " vs " << predicted;
  EXPECT_LT(d100, d25 / 3);  // shrinks with the rate (a fixed lag would not)
  for (const Launched* r : {&r25, &r100}) {
    const auto& l = r->summary["launch"];
    EXPECT_EQ(l["messages"]["missed_at_latch"].get<int>(), 0);
    int missed = 0;  // the total is the nodes' sum
    for (const auto& node : l["nodes"]) missed += node["missed"].get<int>();
    EXPECT_EQ(missed, l["messages"]["missed_at_latch"].get<int>());
    EXPECT_EQ(l["latencies_clock"].get<std::string>(), "sim");  // the lockstep sim clock
    EXPECT_LE(l["latch_lag_p99_s"].get<double>(), 1e-9);  // each latch at t_k itself
    EXPECT_LE(l["sample_jitter_p99_s"].get<double>(), 1e-9);
    expect_no_expired_holds(l);
    EXPECT_TRUE(fs::exists(out25 / "errors.csv"));
    expect_no_orphans(child_pids(r->log));
  }
  for (const fs::path& p : {sampled, naive, out25, out100}) fs::remove_all(p);
}

// Two robots per node process (--nodes-per-process 2: two processes for the paper's four
// robots) run the same law as one per process: at one command per sample the lockstep run is
// again the naive hold, to rounding (see above), and each robot reports on its own.
TEST(Launch, RobotsHostedTwoPerProcessRunTheSameLawAsRobotsAlone) {
  constexpr double kHorizon = 10.0;
  const fs::path naive = run_in_process("hosted-naive", kHorizon, "--set controller.law=naive-hold");
  testing::LoopbackDomain d;
  const fs::path out = scratch("hosted");
  const Launched r = launch(d, out, {"--sim-time", "--duration", "10", "--rate", "25", "--real-time-factor", "0",
                                     "--nodes-per-process", "2"},
                            std::chrono::seconds(180));
  ASSERT_EQ(r.status, 0) << r.log;
  const auto& l = r.summary["launch"];
  EXPECT_EQ(l["outputs"].get<int>(), 251);  // t = 0, 0.04, …, 10
  EXPECT_LT(largest_distance(out, naive), 1e-9) << r.log;
  EXPECT_EQ(l["nodes_per_process"].get<int>(), 2);
  EXPECT_EQ(l["messages"]["missed_at_latch"].get<int>(), 0);
  ASSERT_EQ(l["nodes"].size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const auto& node = l["nodes"][static_cast<std::size_t>(i)];
    EXPECT_EQ(node["robot"].get<int>(), i + 1);
    EXPECT_EQ(node["robots_in_process"].get<int>(), 2);
    EXPECT_GE(node["samples"].get<int>(), 251) << node.dump();
    EXPECT_DOUBLE_EQ(node["cpu_s"].get<double>() * 2, node["process_cpu_s"].get<double>());
  }
  expect_no_expired_holds(l);
  expect_no_orphans(child_pids(r.log), 4);  // plant, leader, two node processes
  fs::remove_all(naive);
  fs::remove_all(out);
}

// The bases saturate: scenarios/turtlebot3.yaml puts the paper's example on TurtleBot3 Burger
// wheels (docs/drive.md), which the law's first commands exceed. The plant gives each cmd_vel
// through the same drive map as `cotrack run`, and a node advances its own pose along what its
// base applies; at one command per sample (10 Hz for T0 = 0.1 s) the network run is again the
// naive hold of the same saturated loop, to rounding.
TEST(Launch, LockstepFleetOnSaturatingBasesIsTheSaturatedNaiveHold) {
  const fs::path scenario = fs::path(COTRACK_SOURCE_DIR) / "scenarios" / "turtlebot3.yaml";
  const fs::path naive = scratch("tb3-naive");
  const std::string cmd = std::string(COTRACK_CLI) + " run " + scenario.string() +
                          " --set simulation.t_final=20 --set controller.law=naive-hold --out " + naive.string() +
                          " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const nlohmann::json in_process = nlohmann::json::parse(testing::slurp(naive / "summary.json"));
  double saturated = 0;
  for (const auto& r : in_process["drive"]["robots"]) saturated = std::max(saturated, r["saturated_fraction"].get<double>());
  ASSERT_GT(saturated, 0.0) << in_process["drive"].dump();  // the wheels do limit this run

  testing::LoopbackDomain d;
  const fs::path out = scratch("tb3");
  const Launched r = launch(d, out, {scenario.string(), "--sim-time", "--duration", "20", "--rate", "10",
                                     "--real-time-factor", "0"},
                            std::chrono::seconds(180));
  ASSERT_EQ(r.status, 0) << r.log;
  EXPECT_EQ(r.summary["launch"]["outputs"].get<int>(), 201);  // t = 0, 0.1, …, 20
  EXPECT_LT(largest_distance(out, naive), 1e-9) << r.log;
  expect_no_expired_holds(r.summary["launch"]);
  expect_no_orphans(child_pids(r.log));
  fs::remove_all(naive);
  fs::remove_all(out);
}

// Robot 3's node is killed at t = 10 s and restarted at t = 15 s (the paper's graph: robot 4
// hears robot 3 only). The others never stop, robot 4 reports the stale edge and its lost path
// to the leader, and both clear once robot 3 speaks again; the formation then recovers.
TEST(Launch, AKilledNodeIsReportedStaleByItsNeighbourAndTheFormationRecoversAfterItsRestart) {
  testing::LoopbackDomain d;
  const fs::path out = scratch("restart");
  const Launched r = launch(d, out,
                            {"--sim-time", "--duration", "30", "--real-time-factor", "0", "--kill-node", "3@10",
                             "--restart-node", "3@15"},
                            std::chrono::seconds(240));
  ASSERT_EQ(r.status, 0) << r.log;
  const auto& l = r.summary["launch"];
  EXPECT_EQ(l["outputs"].get<int>(), 751) << r.log;  // the others and the bases never stopped
  for (const auto& f : l["faults"]) EXPECT_TRUE(f["done"].get<bool>()) << f.dump();
  // Robot 4's events: stale 3 and lost path within stale_after (3·T0) + one sample of the
  // kill; recovered after the restart.
  const auto& node4 = l["nodes"][3];
  ASSERT_EQ(node4["robot"].get<int>(), 4);
  std::map<std::string, double> first;
  for (const auto& e : node4["events"]) first.emplace(e["kind"].get<std::string>(), e["t_s"].get<double>());
  ASSERT_TRUE(first.count("stale") && first.count("lost-path") && first.count("recovered")) << node4.dump();
  // When the launch killed and restarted the node: it acts once it sees the clock pass 10 s
  // and 15 s, which under unpaced lockstep may be some tenths later (it prints the time).
  std::smatch killed_at, restarted_at;
  ASSERT_TRUE(std::regex_search(r.log, killed_at, std::regex("t = ([0-9.]+) s: killed node 3"))) << r.log;
  ASSERT_TRUE(std::regex_search(r.log, restarted_at, std::regex("t = ([0-9.]+) s: restarted node 3"))) << r.log;
  const double kill_s = std::stod(killed_at[1].str()), restart_s = std::stod(restarted_at[1].str());
  EXPECT_GE(kill_s, 10.0);
  // Stale at the first latch more than stale_after (3·T0 = 0.12 s) after robot 3's last
  // broadcast, which went out at most one sample after the kill was decided (the clock runs on
  // while the signal is delivered: 0.2 s allowed for that).
  EXPECT_GE(first["stale"], kill_s);
  EXPECT_LE(first["stale"], kill_s + 0.12 + 0.04 + 0.2) << node4.dump();
  EXPECT_GE(first["recovered"], restart_s);
  // The formation recovers: the tracking error, up to 3.5 m at the kill, is back below a
  // fifth of that at 30 s, and falls over the last 5 s.
  const std::vector<std::string> rows = testing::lines_of(testing::slurp(out / "errors.csv"));
  auto max_error_at = [&](double t) {
    double e = -1;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      double tr, ex, ey;
      int robot;
      if (std::sscanf(rows[i].c_str(), "%lf,%d,%lf,%lf", &tr, &robot, &ex, &ey) == 4 && std::abs(tr - t) < 1e-6)
        e = std::max(e, std::hypot(ex, ey));
    }
    return e;
  };
  const double at_kill = max_error_at(10.0), at_25 = max_error_at(25.0), at_end = max_error_at(30.0);
  ASSERT_GT(at_kill, 0.0);
  EXPECT_LT(at_end, at_kill / 5) << at_kill << " → " << at_end;
  EXPECT_LT(at_end, at_25);
  // REP 105: robot 3's odometry is in robot3/odom, from zero where its base booted. The first
  // node fixed that frame's world pose from its first odometry before t_0; the restarted one,
  // which first hears it at 15 s with the robot elsewhere, gets the same one back from the
  // launch (--odom-origin), to the bit, and uses its odometry from its first message on.
  const std::string node3 = testing::slurp(out / "logs" / "node-3.log");
  std::vector<std::string> origins;
  for (const std::string& line : testing::lines_of(node3))
    if (line.find("robot 3: robot3/odom stands in the world at") != std::string::npos) origins.push_back(line);
  ASSERT_EQ(origins.size(), 2u) << node3;
  EXPECT_EQ(origins[0], origins[1]);
  std::smatch at;  // robot 3's scenario pose, (-0.15, 0.88, 2π/3): its base booted there
  ASSERT_TRUE(std::regex_search(origins[0], at, std::regex("at \\(([^,]+), ([^,]+), ([^)]+)\\)"))) << origins[0];
  EXPECT_EQ(std::stod(at[1].str()), -0.15);
  EXPECT_EQ(std::stod(at[2].str()), 0.88);
  EXPECT_NEAR(std::stod(at[3].str()), 2 * M_PI / 3, 1e-15);
  EXPECT_EQ(node3.find("no origin"), std::string::npos) << node3;
  EXPECT_EQ(l["nodes"][2]["pose_without_origin"].get<int>(), 0) << l["nodes"][2].dump();
  // The restarted node's new pid is named, and nothing outlives the launch.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.log, m, std::regex("restarted node 3 \\(pid ([0-9]+)\\)"))) << r.log;
  std::vector<pid_t> pids = child_pids(r.log);
  expect_no_orphans(pids, 6);  // faults on purpose: one node process per robot
  errno = 0;
  EXPECT_EQ(::kill(static_cast<pid_t>(std::stol(m[1].str())), 0), -1);
  fs::remove_all(out);
}

// In real time (the system clock, paced by the wall), four robots with the leader and the plant
// for 20 s. What the wall adds to the lockstep run is lateness: a latch happens when the
// sample's broadcasts are in (within runtime.gather = T0/10), a cmd_vel reaches the base some
// 0.1 ms after it is sent, and a loaded machine wakes a process late. Those lags vary with the
// machine, so the tolerance is the claim the gather exists for (docs/runtime.md): the fleet stays
// at least ten times closer to the paper's loop than a loop latching data one sample old — and
// that every node takes every sample. The costliest lag is the first command's, which takes a
// robot from rest to the law's 4–5 m/s (docs/runtime.md, "The start"): so sample 0's broadcasts
// go out ahead of t_0, and no node's first latch waits for a message.
TEST(Launch, RealTimeFleetOfFourStaysCloseToTheInProcessRunFor20Seconds) {
  testing::LoopbackDomain d;
  const fs::path out = scratch("realtime");
  const fs::path ideal = run_in_process("rt-ideal", 20, ""), stale = run_in_process("rt-stale", 20, "--set network.delay=0.04");
  const double one_sample_old = distance_at_end(ideal, stale);
  EXPECT_GT(one_sample_old, 0.1);
  const RealTimeLaunch got = launch_on_a_machine_keeping_time(d, out, {"--duration", "20"}, one_sample_old / 10);
  const Launched& r = got.r;
  ASSERT_EQ(r.status, 0) << r.log;
  const auto& l = r.summary["launch"];
  const double deviation = l["deviation_from_simulation_m"].get<double>();
  EXPECT_LT(deviation, one_sample_old / 10) << deviation << " vs " << one_sample_old << "\n" << got.history << r.log;
  // The CPUs were kept from deep idle (runtime/cpu_latency.hpp) where the test may ask it.
  if (::access("/dev/cpu_dma_latency", W_OK) == 0) {
    EXPECT_EQ(l["cpu_latency_us"], 0) << l.dump();
  }
  EXPECT_GE(l["outputs"].get<int>(), 500);  // t = 0, 0.04, …, 20 (the very last may come after the stop)
  EXPECT_DOUBLE_EQ(l["odom_lead_s"].get<double>(), 0.005);  // runtime/plant.hpp: 100 Hz odometry, 50 Hz cmd_vel
  // Every node took every sample of [0, 20 s] (501) — a restarted or stalled one would skip.
  for (const auto& node : l["nodes"]) {
    EXPECT_GE(node["samples"].get<int>(), 501) << node.dump();
    EXPECT_TRUE(node["sample_0_sent_ahead"].get<bool>()) << node.dump();
    EXPECT_EQ(node["first_latch_wait_s"].get<double>(), 0.0) << node.dump();
  }
  // The leader's instants are kept as a node's are: on two threads where there are two cores.
  ASSERT_TRUE(l["leader"].is_object()) << l.dump();
  EXPECT_GE(l["leader"]["samples"].get<int>(), 501) << l["leader"].dump();
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(::sched_getaffinity(0, sizeof set, &set), 0);
  EXPECT_EQ(l["leader"]["control_threads"].get<int>(), std::min(2, CPU_COUNT(&set))) << l["leader"].dump();
  expect_no_orphans(child_pids(r.log));
  for (const fs::path& p : {ideal, stale, out}) fs::remove_all(p);
}

// The same claim with two robots per node process, on the system clock for 10 s: the host's
// gathers and sleeps over several robots keep every sample and the same closeness.
TEST(Launch, RealTimeFleetHostedTwoPerProcessStaysCloseToTheInProcessRun) {
  testing::LoopbackDomain d;
  const fs::path out = scratch("realtime-hosted");
  const fs::path ideal = run_in_process("rth-ideal", 10, ""),
                 stale = run_in_process("rth-stale", 10, "--set network.delay=0.04");
  const double one_sample_old = distance_at_end(ideal, stale);
  EXPECT_GT(one_sample_old, 0.1);
  const RealTimeLaunch got =
      launch_on_a_machine_keeping_time(d, out, {"--duration", "10", "--nodes-per-process", "2"}, one_sample_old / 10);
  const Launched& r = got.r;
  ASSERT_EQ(r.status, 0) << r.log;
  const auto& l = r.summary["launch"];
  const double deviation = l["deviation_from_simulation_m"].get<double>();
  EXPECT_LT(deviation, one_sample_old / 10) << deviation << " vs " << one_sample_old << "\n" << got.history << r.log;
  // Each host runs a control thread per core (two at most by default), all woken at each due
  // instant: the first takes the sample, and the others find it done — no sample, broadcast or
  // command twice. The paper's graph has 6 edges: one broadcast each per sample.
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(::sched_getaffinity(0, sizeof set, &set), 0);
  const int threads = std::min(2, CPU_COUNT(&set));
  EXPECT_EQ(l["control_threads"].get<int>(), threads);
  int most_samples = 0;
  for (const auto& node : l["nodes"]) {
    EXPECT_GE(node["samples"].get<int>(), 251) << node.dump();  // t = 0, 0.04, …, 10
    EXPECT_LE(node["samples"].get<int>(), 256) << node.dump();  // one sample taken twice would double it
    EXPECT_LE(node["commands"].get<int>(), 2 * 256) << node.dump();  // 50 Hz: two per T0
    EXPECT_EQ(node["robots_in_process"].get<int>(), 2);
    EXPECT_EQ(node["control_threads"].get<int>(), threads);
    most_samples = std::max(most_samples, node["samples"].get<int>());
  }
  const auto& m = l["messages"];
  // At most one broadcast per edge and sample, and the leader's of the sample after robot 1's
  // last: it comes T0/2 ahead of its instant and is handed over once robot 1 has latched its
  // last sample (NodeCore holds a sample not reached yet).
  EXPECT_LE(m["received"].get<int>() + m["dropped"].get<int>(), 6 * most_samples + 1) << m.dump();
  expect_no_orphans(child_pids(r.log), 4);
  for (const fs::path& p : {ideal, stale, out}) fs::remove_all(p);
}

TEST(Launch, BroadcastsDroppedAtTheReceiveStepFollowTheSimulatorsLossModel) {
  testing::LoopbackDomain d;
  const fs::path out = scratch("loss");
  const Launched r = launch(d, out,
                            {"--sim-time", "--duration", "4", "--real-time-factor", "0", "--loss", "0.3", "--seed", "3",
                             "--set", "runtime.stale_after=1e9"},
                            std::chrono::seconds(120));
  ASSERT_EQ(r.status, 0) << r.log;
  const auto& m = r.summary["launch"]["messages"];
  const double dropped = m["dropped"].get<double>(), received = m["received"].get<double>();
  const double n = dropped + received;
  EXPECT_NEAR(dropped / n, 0.3, 4 * std::sqrt(0.3 * 0.7 / n));
  // The reference is `cotrack run` with the same loss and seed: the same messages are lost.
  // What differs is the gather (a node cannot know a message is lost, so it waits the whole
  // T0/10 and latches late) and the command hold: small against what the loss itself does,
  // which is the distance between the lossy and the ideal in-process runs.
  const double deviation = r.summary["launch"]["deviation_from_simulation_m"].get<double>();
  const fs::path ideal = run_in_process("ideal", 4, ""),
                 lossy = run_in_process("lossy", 4, "--set network.loss=0.3 --set seed=3");
  const double loss_effect = distance_at_end(ideal, lossy);
  EXPECT_LT(deviation, loss_effect / 4) << deviation << " vs the loss's own " << loss_effect << "\n" << r.log;
  fs::remove_all(ideal);
  fs::remove_all(lossy);
  expect_no_orphans(child_pids(r.log));
  fs::remove_all(out);
}

TEST(Launch, CtrlCStopsEveryProcessAndWritesNothingHalfDone) {
  testing::LoopbackDomain d;
  const fs::path out = scratch("sigint");
  std::vector<std::string> argv{COTRACK_CLI, "launch", "--out", out.string(), "--domain", d.arg(), "--duration", "60"};
  testing::ChildProcess p(argv, out.string() + ".log");
  std::vector<pid_t> pids;
  for (int i = 0; i < 100 && pids.empty(); ++i) {  // at most 10 s for it to start its children
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    pids = child_pids(p.log());
  }
  ASSERT_EQ(pids.size(), default_processes()) << p.log();
  std::this_thread::sleep_for(std::chrono::seconds(3));
  ::kill(p.pid(), SIGINT);
  const std::optional<int> st = p.wait_exit(std::chrono::seconds(20));
  ASSERT_TRUE(st) << p.log();
  expect_no_orphans(pids);
  fs::remove_all(out);
}

}  // namespace
}  // namespace cotrack
