// A fleet across machines, made of network namespaces on this one (issue 20 §3): the launch
// and its recorder in one, the bases (the plant) in another, the leader in a third, the nodes
// split over two more — each joined to a bridge by its own veth pair. Cyclone DDS is pinned by
// the lab's own configuration (NetnsLab::write_cyclone_config) to each namespace's veth end,
// without multicast: discovery by unicast to the lab's addresses, as docs/deploy.md's
// "Networks without multicast" configures a real fleet. `cotrack launch --prefix ROLE='ip netns
// exec NS'` starts each process in its namespace, as a deployment starts one per machine.
//
// The one place a test leaves 127.0.0.1: the project's rule allows DDS beyond loopback only
// inside network namespaces the test creates and removes. Every DDS process here is started by
// `ip netns exec` into one of them (the launch too), and speaks only to the lab's addresses on
// its veth. Every address lives on the test's own veth pairs and bridge, inside namespaces the test
// creates and removes; the bridge is itself in a namespace, so nothing is added to this
// machine's own network stack and no traffic leaves the namespaces. Without the right to
// create namespaces (not root, no `ip`), the test skips with one line.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <iostream>
#include <string>
#include <vector>

#include "support/child_process.hpp"
#include "support/loopback_dds.hpp"
#include "support/text_files.hpp"
#include "support/trajectory_files.hpp"

namespace cotrack {
namespace {

namespace fs = std::filesystem;

std::string ip_executable() {
  for (const char* p : {"/usr/sbin/ip", "/sbin/ip", "/usr/bin/ip", "/bin/ip"})
    if (::access(p, X_OK) == 0) return p;
  return "";
}

/// Namespaces joined by a bridge (in a namespace of its own), made at construction and removed
/// at destruction; ok() false, with why(), when they could not be made.
class NetnsLab {
 public:
  NetnsLab(const std::string& tag, const std::vector<std::string>& members) : ip_(ip_executable()) {
    if (ip_.empty()) {
      why_ = "no ip(8) on this machine";
      return;
    }
    hub_ = tag + "-hub";
    if (!run({"netns", "add", hub_})) {
      why_ = "cannot create network namespaces here (needs root: " + last_error_ + ")";
      hub_.clear();
      return;
    }
    ok_ = run({"-n", hub_, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0"}) &&
          run({"-n", hub_, "link", "set", "br0", "up"});
    for (std::size_t i = 0; ok_ && i < members.size(); ++i) {
      const std::string ns = tag + "-" + members[i], port = "v" + std::to_string(i);
      if (!run({"netns", "add", ns})) {
        ok_ = false;
        break;
      }
      names_[members[i]] = ns;
      ports_[members[i]] = port;
      const std::string address = "10.213.0." + std::to_string(10 + i) + "/24";
      ok_ = run({"-n", hub_, "link", "add", port, "type", "veth", "peer", "name", "eth0", "netns", ns}) &&
            run({"-n", hub_, "link", "set", port, "master", "br0", "up"}) &&
            run({"-n", ns, "addr", "add", address, "dev", "eth0"}) && run({"-n", ns, "link", "set", "eth0", "up"}) &&
            run({"-n", ns, "link", "set", "lo", "up"});
      addresses_.push_back(address.substr(0, address.find('/')));
    }
    if (!ok_) why_ = "could not build the namespaces: " + last_error_;
  }
  ~NetnsLab() {
    for (const auto& [member, ns] : names_) run({"netns", "del", ns});  // takes its veth pair with it
    if (!hub_.empty()) run({"netns", "del", hub_});
  }
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;

  /// A Cyclone DDS configuration for the namespaces' processes: the interface eth0 (each
  /// namespace's veth end, its only link besides lo), no multicast, unicast discovery to the
  /// lab's addresses (16 participant indices per address: a namespace runs at most 3 processes
  /// here). Returns its CYCLONEDDS_URI.
  std::string write_cyclone_config(const fs::path& file) const {
    std::string peers;
    for (const std::string& a : addresses_) peers += "<Peer address=\"" + a + "\"/>";
    testing::write_text(file, "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"eth0\"/>"
                              "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
                              "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>16</MaxAutoParticipantIndex>"
                              "<Peers>" + peers + "</Peers></Discovery></Domain></CycloneDDS>\n");
    return "CYCLONEDDS_URI=file://" + file.string();
  }

  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  const std::string& ip() const { return ip_; }
  /// The namespace of `member`.
  std::string ns(const std::string& member) const { return names_.at(member); }
  /// The bridge's port of `member` (in the hub namespace), as `ip -n HUB link set PORT down`
  /// takes the member's link down.
  std::string port_command(const std::string& member, const std::string& state) const {
    return ip_ + " -n " + hub_ + " link set " + ports_.at(member) + " " + state;
  }
  /// `ip netns exec NS`, as a launch's --prefix.
  std::string exec_prefix(const std::string& member) const { return ip_ + " netns exec " + ns(member); }
  /// Packets `member` sent ("tx") or received ("rx") on its link so far.
  long long packets(const std::string& member, const std::string& direction) {
    const auto r = cotrack::testing::run_child(
        {ip_, "netns", "exec", ns(member), "cat", "/sys/class/net/eth0/statistics/" + direction + "_packets"});
    return r.status == 0 ? std::stoll(r.out) : -1;
  }

 private:
  bool run(std::vector<std::string> args) {
    args.insert(args.begin(), ip_);
    const auto r = cotrack::testing::run_child(args);
    if (r.status != 0) last_error_ = r.err.empty() ? "status " + std::to_string(r.status) : r.err;
    while (!last_error_.empty() && last_error_.back() == '\n') last_error_.pop_back();
    return r.status == 0;
  }
  std::string ip_, hub_, why_, last_error_;
  std::map<std::string, std::string> names_, ports_;
  std::vector<std::string> addresses_;  // each member's, on its veth
  bool ok_ = false;
};

// In lockstep at one command per sample the launch is the naive hold to rounding (the loopback
// launch tests, tests/launch/launch_test.cpp, say why), wherever its processes run: across
// namespaces it must be the same fleet, message for message.
//
// It once flaked, and was disabled (2026-12-24) until two start-up races were found, both
// absent on loopback (docs/deploy.md, "Lockstep across machines", has the runs):
// - 7 of 21 runs on the loaded 2-core machine missed one or two latches of sample 0 (robot 3
//   those of robots 1 and 2; robot 1 the leader's or robot 4's) and left the naive hold by
//   0.039–0.155 m. Each miss was a broadcast refused as ahead of the receiver's clock
//   (refused_ahead = missed in every failed run): a node's first answer to the lockstep clock
//   says nothing is due to it before t_0, the plant ran the clock there without it, and an
//   in-neighbour in another namespace broadcast sample 0 while the receiver still read
//   t_0 − 0.06 to 0.6 s (under multicast discovery then, the clock came by multicast, the
//   broadcast by unicast). A node now
//   judges "ahead" against the clock its answer let the fleet reach (NodeCore::clock_may_reach).
// - Then 5 of 150 runs lacked 5–35 output times: the launch's recorder matched the leader's
//   odometry 18–45 ms after the leader's side had, when the clock was 0.5–1.4 s past t_0. The
//   leader now waits at t_0 until its odometry's readers acknowledge it (transient-local, so
//   one that matched after the write still gets it).
// Since: 140 runs in a row, 0.9–1.4 s each.
TEST(NetnsFleet, AFleetSpreadOverFiveNamespacesOnABridgeIsTheLoopbackFleet) {
  const std::string tag = "ctk" + std::to_string(::getpid());
  NetnsLab lab(tag, {"launch", "bases", "leader", "nodes12", "nodes34"});
  if (!lab.ok()) GTEST_SKIP() << "network namespaces: " << lab.why();

  const fs::path scratch = fs::temp_directory_path() / (tag + "-netns");
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  const fs::path naive = scratch / "naive", out = scratch / "fleet";
  const auto run = testing::run_child({COTRACK_CLI, "run", "--set", "simulation.t_final=10", "--set",
                                       "controller.law=naive-hold", "--out", naive.string()},
                                      {.timeout_s = 120});
  ASSERT_EQ(run.status, 0) << run.err;

  testing::LoopbackDomain domain;  // the id is claimed as by every test; the file is not used
  const std::vector<std::string> argv{
      "/usr/bin/env", "-u", "ROS_DOMAIN_ID", lab.write_cyclone_config(scratch / "cyclonedds.xml"), lab.ip(), "netns",
      "exec", lab.ns("launch"),
      COTRACK_CLI, "launch", "--out", out.string(), "--domain", domain.arg(), "--sim-time", "--duration", "10",
      "--rate", "25", "--real-time-factor", "0", "--nodes-per-process", "2",
      "--prefix", "plant=" + lab.exec_prefix("bases"), "--prefix", "leader=" + lab.exec_prefix("leader"),
      "--prefix", "node:1=" + lab.exec_prefix("nodes12"), "--prefix", "node:3=" + lab.exec_prefix("nodes34")};
  testing::ChildProcess launch(argv, scratch / "launch.log");
  const std::optional<int> status = launch.wait_exit(std::chrono::seconds(240));
  const int code = status ? *status : launch.stop();
  const std::string log = launch.log();
  ASSERT_EQ(code, 0) << log;

  // Each namespace took part. The ones that host a process sent at least one message per
  // output time on their own link (the leader its broadcast, each node its robots' broadcasts
  // and commands, the bases their odometry); the launch, a reader only, heard at least one
  // odometry per output time on its link. Had a process run anywhere else, its namespace would
  // have sent only discovery's few dozen packets (the launch's own: 63 here).
  for (const char* m : {"bases", "leader", "nodes12", "nodes34"}) EXPECT_GT(lab.packets(m, "tx"), 251) << m;
  EXPECT_GT(lab.packets("launch", "rx"), 251);

  const nlohmann::json summary = nlohmann::json::parse(testing::slurp(out / "summary.json"));
  const auto& l = summary["launch"];
  EXPECT_EQ(l["outputs"].get<int>(), 251);  // t = 0, 0.04, …, 10
  EXPECT_EQ(l["messages"]["missed_at_latch"].get<int>(), 0);
  EXPECT_EQ(l["messages"]["refused_implausible"].get<int>(), 0);  // every broadcast was its sender's
  // The launch's recorder acknowledged the leader's odometry of t_0 before the leader went on.
  EXPECT_FALSE(l["leader"]["odometry_unacknowledged"].get<bool>()) << l["leader"].dump();
  std::printf("netns fleet: the leader waited %.4f s at t_0 for its odometry's readers\n",
              l["leader"]["odometry_ack_wait_s"].get<double>());
  EXPECT_EQ(testing::positions(out).size(), 251u * 5);  // the leader and four robots at each output
  EXPECT_LT(testing::largest_distance(out, naive), 1e-9) << log;
  // A failed run keeps its folder (summary.json, the node logs and reports) to be read.
  if (::testing::Test::HasFailure()) std::cerr << "kept: " << scratch.string() << "\n";
  else fs::remove_all(scratch);
}

/// The first event of robot `robot`'s node of `kind` about `neighbour`, at or after `from_s`
/// (its t_s; NaN when there is none).
double event_time(const nlohmann::json& launch, int robot, const std::string& kind, int neighbour, double from_s) {
  for (const auto& node : launch["nodes"]) {
    if (node["robot"].get<int>() != robot || !node["events"].is_array()) continue;
    for (const auto& e : node["events"])
      if (e["kind"] == kind && e.value("neighbour", -1) == neighbour && e["t_s"].get<double>() >= from_s)
        return e["t_s"].get<double>();
  }
  return NAN;
}

// A partition (issue 20 §3): robot 3's node alone in its namespace, its link down for 2 s at
// t = 8 s and back up, on the system clock. Robot 4, its out-neighbour, must report it stale
// and then speaking again; robot 3's base, cut off from its node, must stop by its cmd_vel
// timeout; and the formation must come back to the run it would have been.
//
// Bounds, from the node's rules (runtime.md, "Faults"): robot 3's last broadcast before the cut
// is of sample 8.00 (or 8.04 in flight); robot 4 leaves it out at its first sample whose age
// passes stale_after = 3·T0 = 0.12 s, so by t_down + 0.12 + 2·T0 = 8.2 s (measured: 8.16). Once
// the link is back, the next broadcast, T0 later, gets through: recovered by t_up + 0.5 s, 6
// times the 0.08 s measured. The base: its last command left the node at most one command
// period (20 ms) before the cut, so it stops at most cmd_vel_timeout = 0.5 s after t_down, and
// trajectory.csv shows it at the next output, T0 later (measured: v = 0 from 8.52 s). The
// formation: the deviation from `cotrack run` peaks after the cut (4.74 m measured, the base
// standing still for 1.5 s) and then decays with the loop
// (measured: 0.363 m at 25 s, 13 times below the peak); at 25 s it must be 4 times below it.
TEST(NetnsFleet, ARobotCutOffForTwoSecondsIsReportedStaleItsBaseStopsAndTheFormationRecovers) {
  const std::string tag = "ctk" + std::to_string(::getpid());
  NetnsLab lab(tag, {"launch", "bases", "leader", "nodes", "robot3"});
  if (!lab.ok()) GTEST_SKIP() << "network namespaces: " << lab.why();

  const fs::path scratch = fs::temp_directory_path() / (tag + "-partition");
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  const fs::path reference = scratch / "run", out = scratch / "fleet";
  const auto run = testing::run_child({COTRACK_CLI, "run", "--set", "simulation.t_final=25", "--out", reference.string()},
                                      {.timeout_s = 120});
  ASSERT_EQ(run.status, 0) << run.err;

  constexpr double kDown = 8.0, kUp = 10.0;
  testing::LoopbackDomain domain;
  const std::vector<std::string> argv{
      "/usr/bin/env", "-u", "ROS_DOMAIN_ID", lab.write_cyclone_config(scratch / "cyclonedds.xml"), lab.ip(), "netns",
      "exec", lab.ns("launch"),
      COTRACK_CLI, "launch", "--out", out.string(), "--domain", domain.arg(), "--duration", "25",
      "--nodes-per-process", "1",
      "--prefix", "plant=" + lab.exec_prefix("bases"), "--prefix", "leader=" + lab.exec_prefix("leader"),
      "--prefix", "nodes=" + lab.exec_prefix("nodes"), "--prefix", "node:3=" + lab.exec_prefix("robot3"),
      "--exec-at", "8=" + lab.port_command("robot3", "down"), "--exec-at", "10=" + lab.port_command("robot3", "up")};
  testing::ChildProcess launch(argv, scratch / "launch.log");
  const std::optional<int> status = launch.wait_exit(std::chrono::seconds(240));
  const int code = status ? *status : launch.stop();
  const std::string log = launch.log();
  ASSERT_EQ(code, 0) << log;

  const nlohmann::json summary = nlohmann::json::parse(testing::slurp(out / "summary.json"));
  const auto& l = summary["launch"];
  ASSERT_EQ(l["commands"].size(), 2u);
  for (const auto& c : l["commands"]) EXPECT_EQ(c["status"].get<int>(), 0) << c.dump();
  const double down_s = l["commands"][0]["ran_at_s"].get<double>(), up_s = l["commands"][1]["ran_at_s"].get<double>();
  EXPECT_NEAR(down_s, kDown, 0.1);
  EXPECT_NEAR(up_s, kUp, 0.1);

  const double stale = event_time(l, 4, "stale", 3, down_s), back = event_time(l, 4, "recovered", 3, down_s);
  EXPECT_GE(stale, down_s) << log;
  EXPECT_LE(stale, down_s + 0.12 + 2 * 0.04) << log;
  EXPECT_GE(back, up_s) << log;
  EXPECT_LE(back, up_s + 0.5) << log;

  int stopped_rows = 0;
  for (const std::string& row : testing::lines_of(testing::slurp(out / "trajectory.csv"))) {
    double t, x, y, theta, v;
    int robot;
    if (std::sscanf(row.c_str(), "%lf,%d,%lf,%lf,%lf,%lf", &t, &robot, &x, &y, &theta, &v) != 6 || robot != 3) continue;
    if (t >= down_s + 0.5 + 0.04 + 0.02 && t <= up_s) {
      EXPECT_EQ(v, 0.0) << "robot 3's base still moving at t = " << t;
      ++stopped_rows;
    }
    if (t > 1 && t < down_s) EXPECT_GT(std::abs(v), 0.1) << "robot 3 at t = " << t;  // it drove before the cut
  }
  EXPECT_GE(stopped_rows, 30);  // [8.56, 10] on the 0.04 s grid

  const double after_cut = testing::largest_distance(out, reference, kDown);
  const double at_end = testing::largest_distance(out, reference, 24.9);
  EXPECT_GT(after_cut, 0.1);  // the cut did cost something to recover from
  EXPECT_LT(at_end, after_cut / 4) << after_cut << " → " << at_end << "\n" << log;
  fs::remove_all(scratch);
}

}  // namespace
}  // namespace cotrack
