// `cotrack plant` and `cotrack leader` as child processes on a loopback domain of their own,
// heard by this test through the runtime's readers: the time origin, the leader's broadcasts
// against the in-process reference, the bases' odometry, cmd_vel integrated along exact arcs,
// sim time, clean exits on SIGTERM, and bad input (exit 2, one line).

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <map>
#include <set>
#include <fstream>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>

#include "cli/cli_support.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/runtime/clock.hpp"
#include "cotrack/runtime/conversions.hpp"
#include "cotrack/runtime/dds.hpp"
#include "cotrack/runtime/domain.hpp"
#include "cotrack/sim/leader_path.hpp"
#include "support/loopback_dds.hpp"
#include "support/source_files.hpp"
#include "support/text_files.hpp"

namespace cotrack::runtime {
namespace {

using namespace std::chrono_literals;
using cotrack::testing::ChildProcess;
using cotrack::testing::LoopbackDomain;
using cotrack::testing::TempDir;
using cotrack::testing::wait_for;

using cotrack::testing::kPaperYaml;
constexpr std::int64_t kNsPerS = 1'000'000'000;

/// The leader's pose at t_k from its own broadcast, against leader_path() — the reference
/// (re-01) integrated by the dense Dormand–Prince stepper at 1e-12 per step, independently of
/// the leader process's stepper (collocation of ω0 and Gauss–Lobatto for the position, error
/// ~1e-13 per interval). Over the ≤ 60 intervals compared, at |pose| ≲ 20, their difference is
/// bounded by 60 · 20 · 1e-12 ≈ 1e-9; the tolerance allows 10× that.
constexpr double kLeaderTolerance = 1e-8;

/// What the test heard on one domain.
struct Heard {
  std::vector<wire::Broadcast> broadcasts;
  std::vector<wire::Odometry> leader_odom;
  std::map<int, std::vector<wire::Odometry>> odom;  // robot → messages in arrival order
  std::vector<wire::Clock> clock;
};

class Listener {
 public:
  Listener(const Participant& p, int robots, bool sim)
      : origin(p),
        broadcasts_(p, TopicNames::leader_broadcast(), QosProfile{QosProfile::Reliability::best_effort,
                                                                   QosProfile::Durability::volatile_, 200}),
        leader_odom_(p, TopicNames::leader_odom(), QosProfile::subscribe_best_effort(200)) {
    for (int i = 1; i <= robots; ++i)
      odom_.emplace(i, std::make_unique<Reader<wire::Odometry>>(p, TopicNames().odom(i),
                                                                QosProfile::subscribe_best_effort(200)));
    if (sim) clock_ = std::make_unique<Reader<wire::Clock>>(p, TopicNames::clock(), QosProfile::subscribe_best_effort(1000));
  }
  void drain() {
    for (auto& r : broadcasts_.take()) heard.broadcasts.push_back(r.message);
    for (auto& r : leader_odom_.take()) heard.leader_odom.push_back(r.message);
    for (auto& [i, reader] : odom_)
      for (auto& r : reader->take()) heard.odom[i].push_back(r.message);
    if (clock_)
      for (auto& r : clock_->take()) heard.clock.push_back(r.message);
  }
  OriginListener origin;
  Heard heard;

 private:
  Reader<wire::Broadcast> broadcasts_;
  Reader<wire::Odometry> leader_odom_;
  std::map<int, std::unique_ptr<Reader<wire::Odometry>>> odom_;
  std::unique_ptr<Reader<wire::Clock>> clock_;
};

/// Checks the leader's broadcasts and odometry against the reference; returns the k's heard.
std::vector<std::int64_t> check_leader(const Heard& h, const Scenario& s, const TimeOrigin& origin,
                                       double max_lateness_s) {
  const double T0 = s.controller.period_s;
  std::vector<std::int64_t> ks;
  std::int64_t last_k = -1;
  const std::vector<Pose> ref = leader_path(s.leader, 5.0, {T0});
  double worst = 0.0, worst_late = 0.0;
  for (const wire::Broadcast& b : h.broadcasts) {
    EXPECT_EQ(b.robot_id, 0);
    EXPECT_GT(b.k, last_k) << "sample indices increase";
    last_k = b.k;
    ks.push_back(b.k);
    const std::int64_t t_k = origin.ns + nanoseconds_from_seconds(static_cast<double>(b.k) * T0);
    const double lateness = 1e-9 * static_cast<double>(nanoseconds_of(b.header.stamp) - t_k);
    EXPECT_GE(lateness, 0.0) << "sent at or after t_k (k = " << b.k << ")";
    EXPECT_LT(lateness, max_lateness_s) << "k = " << b.k;
    const Pose& r = ref.at(static_cast<std::size_t>(b.k));
    EXPECT_NEAR(b.x, r.x, kLeaderTolerance) << "k = " << b.k;
    EXPECT_NEAR(b.y, r.y, kLeaderTolerance) << "k = " << b.k;
    EXPECT_NEAR(b.theta, r.theta, kLeaderTolerance) << "k = " << b.k;
    worst = std::max({worst, std::abs(b.x - r.x), std::abs(b.y - r.y), std::abs(b.theta - r.theta)});
    worst_late = std::max(worst_late, lateness);
  }
  std::printf("leader: %zu broadcasts, largest deviation from the reference %.3g, latest send %.3g s after t_k\n",
              h.broadcasts.size(), worst, worst_late);
  for (const wire::Odometry& o : h.leader_odom) {
    const std::int64_t since = nanoseconds_of(o.header.stamp) - origin.ns;
    const std::int64_t period = nanoseconds_from_seconds(T0);
    EXPECT_EQ(since % period, 0) << "stamped exactly at a t_k";
    const std::size_t k = static_cast<std::size_t>(since / period);
    const PlanarOdometry p = *planar_of(o);
    EXPECT_NEAR(p.x, ref.at(k).x, kLeaderTolerance);
    EXPECT_NEAR(p.y, ref.at(k).y, kLeaderTolerance);
    EXPECT_NEAR(std::remainder(p.yaw - ref.at(k).theta, 2 * kPi), 0.0, kLeaderTolerance);
    const double t = static_cast<double>(k) * T0;
    EXPECT_NEAR(p.velocity.v, s.leader.v0(t), 1e-12);
    EXPECT_NEAR(p.velocity.omega, s.leader.omega0(t), 1e-12);
    EXPECT_EQ(o.child_frame_id, "leader");
  }
  return ks;
}

TEST(Processes, PlantAndLeaderOnTheSystemClock) {
  LoopbackDomain domain;
  TempDir dir;
  const Scenario s = load_scenario_file(kPaperYaml);
  const Participant p(domain.id());
  Listener listen(p, s.num_robots(), false);
  ChildProcess plant({COTRACK_CLI, "plant", kPaperYaml, "--domain", domain.arg()}, dir.path() / "plant.log");
  ChildProcess leader({COTRACK_CLI, "leader", kPaperYaml, "--domain", domain.arg(), "--start-delay", "0.5", "--duration", "2"},
                      dir.path() / "leader.log");

  const std::optional<TimeOrigin> origin = listen.origin.wait(30s);
  ASSERT_TRUE(origin) << leader.log();
  EXPECT_EQ(origin->source, ClockSource::system);
  EXPECT_EQ(origin->ns % kNsPerS, 0) << "a whole second";
  // The leader sends k = 0..50 (t_50 = 2 s) and exits by itself.
  ASSERT_TRUE(wait_for([&] {
    listen.drain();
    return !leader.running();
  }, 60s)) << leader.log();
  listen.drain();
  EXPECT_EQ(leader.poll(), 0) << leader.log();
  EXPECT_NE(leader.log().find("stopped after 51 samples"), std::string::npos) << leader.log();

  const std::vector<std::int64_t> ks = check_leader(listen.heard, s, *origin, 1.0);
  EXPECT_GE(ks.size(), 45u) << "best effort on loopback loses (almost) nothing";
  EXPECT_EQ(ks.back(), 50);
  EXPECT_GE(listen.heard.leader_odom.size(), 45u);

  // The bases stand still where they booted until commanded: as a real base's (REP 105), their
  // odometry is zero in their own odom frame, which starts there.
  for (int i = 1; i <= s.num_robots(); ++i) {
    const auto& msgs = listen.heard.odom[i];
    ASSERT_GE(msgs.size(), 20u) << "robot " << i << ": " << plant.log();
    for (const wire::Odometry& o : msgs) {
      const PlanarOdometry q = *planar_of(o);
      EXPECT_EQ(q.x, 0.0);
      EXPECT_EQ(q.y, 0.0);
      EXPECT_EQ(q.yaw, 0.0);
      EXPECT_EQ(o.header.frame_id, "robot" + std::to_string(i) + "/odom");
      EXPECT_EQ(o.child_frame_id, "robot" + std::to_string(i) + "/base_link");
    }
  }

  // Robot 2, commanded (v, ω), moves along one circle: its centre (x − (v/ω) sin θ,
  // y + (v/ω) cos θ) stays put and its heading turns by ω per second of odometry stamps.
  const Velocity u{0.5, 0.8};
  Writer<wire::Twist> cmd(p, TopicNames().cmd_vel(2), QosProfile::publish_default());
  ASSERT_TRUE(wait_for([&] { return cmd.matched_readers() >= 1; }, 10s));
  listen.heard.odom[2].clear();
  const auto until = std::chrono::steady_clock::now() + 800ms;
  while (std::chrono::steady_clock::now() < until) {
    cmd.write(twist_of(u));  // the same command again and again: still the same arc
    std::this_thread::sleep_for(50ms);
    listen.drain();
  }
  std::vector<PlanarOdometry> moving;
  for (const wire::Odometry& o : listen.heard.odom[2])
    if (o.twist.twist.linear.x == u.v) moving.push_back(*planar_of(o));
  ASSERT_GE(moving.size(), 20u) << plant.log();
  const double r = u.v / u.omega;
  HeadingUnwrapper unwrap;
  const double theta0 = unwrap.feed(moving.front().yaw);
  const double cx = moving.front().x - r * std::sin(theta0), cy = moving.front().y + r * std::cos(theta0);
  for (const PlanarOdometry& q : moving) {
    const double theta = unwrap.feed(q.yaw);
    EXPECT_NEAR(q.x - r * std::sin(theta), cx, 1e-9);
    EXPECT_NEAR(q.y + r * std::cos(theta), cy, 1e-9);
    EXPECT_NEAR(theta - theta0, u.omega * 1e-9 * static_cast<double>(q.stamp_ns - moving.front().stamp_ns), 1e-9);
  }

  EXPECT_EQ(plant.stop(), 0) << plant.log();
  EXPECT_FALSE(plant.was_killed());
  EXPECT_NE(plant.log().find("stopped after"), std::string::npos) << plant.log();
}

TEST(Processes, ThePlantIsTheClockUnderSimTime) {
  LoopbackDomain domain;
  TempDir dir;
  const Scenario s = load_scenario_file(kPaperYaml);
  const Participant p(domain.id());
  Listener listen(p, s.num_robots(), true);
  ChildProcess plant({COTRACK_CLI, "plant", kPaperYaml, "--domain", domain.arg(), "--sim-time", "--real-time-factor", "2"},
                     dir.path() / "plant.log");
  ChildProcess leader({COTRACK_CLI, "leader", kPaperYaml, "--domain", domain.arg(), "--sim-time", "--start-delay", "0.5",
                       "--duration", "1.2"},
                      dir.path() / "leader.log");
  const std::optional<TimeOrigin> origin = listen.origin.wait(30s);
  ASSERT_TRUE(origin) << leader.log();
  EXPECT_EQ(origin->source, ClockSource::sim);
  EXPECT_EQ(origin->ns % kNsPerS, 0);
  ASSERT_TRUE(wait_for([&] {
    listen.drain();
    return !leader.running();
  }, 60s)) << leader.log() << plant.log();
  listen.drain();
  EXPECT_EQ(leader.poll(), 0) << leader.log() << plant.log();
  EXPECT_NE(leader.log().find("stopped after 31 samples"), std::string::npos) << leader.log();

  // On sim time the leader answers within a few clock steps of t_k.
  const std::vector<std::int64_t> ks = check_leader(listen.heard, s, *origin, 0.1);
  EXPECT_GE(ks.size(), 25u);

  // The clock: whole steps of 1 ms. Odometry: stamped with sim time on the 10 ms grid, so the
  // sampling instants t_k (a whole second + k·40 ms) are among the stamps.
  ASSERT_GE(listen.heard.clock.size(), 100u);
  for (const wire::Clock& c : listen.heard.clock) EXPECT_EQ(nanoseconds_of(c.clock) % 1'000'000, 0);
  std::set<std::int64_t> stamps;
  for (const wire::Odometry& o : listen.heard.odom[1]) {
    const std::int64_t t = nanoseconds_of(o.header.stamp);
    EXPECT_EQ(t % 10'000'000, 0) << t;
    stamps.insert(t);
  }
  int hits = 0;
  for (std::int64_t k : ks) hits += stamps.count(origin->ns + k * 40'000'000);
  EXPECT_GE(hits, 20) << "odometry stamped exactly at the sampling instants";

  EXPECT_EQ(plant.stop(), 0) << plant.log();
  EXPECT_FALSE(plant.was_killed());
}

// A simulator that stops leaves its clock standing: the leader gives up after --clock-wait
// seconds of wall time without the clock moving (exit 1, saying where it stood), instead of
// waiting for ever.
TEST(Processes, TheLeaderGivesUpWhenTheSimClockStandsStill) {
  LoopbackDomain domain;
  TempDir dir;
  const Participant p(domain.id());
  Writer<wire::Clock> sim(p, TopicNames::clock(), QosProfile::publish_default());
  ChildProcess leader({COTRACK_CLI, "leader", kPaperYaml, "--domain", domain.arg(), "--sim-time", "--start-delay", "0.5",
                       "--clock-wait", "1"},
                      dir.path() / "leader.log");
  ASSERT_TRUE(wait_for([&] { return sim.matched_readers() >= 1; }, 10s)) << leader.log();
  // 0.6 s of sim time, past the origin (t = 1 s on this clock, from its first tick at 0.1 s)
  // into the broadcasts, then nothing.
  for (int ms = 100; ms <= 1600; ms += 10) {
    sim.write({time_from_nanoseconds(ms * 1'000'000LL)});
    std::this_thread::sleep_for(2ms);
  }
  const auto stopped = std::chrono::steady_clock::now();
  ASSERT_TRUE(wait_for([&] { return !leader.running(); }, 20s)) << leader.log();
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped).count();
  EXPECT_EQ(leader.poll(), 1) << leader.log();
  EXPECT_NE(leader.log().find("the sim clock stood still at 1.600000000 s for 1 s"), std::string::npos)
      << leader.log();
  // 1 s of standing still, plus one 200 ms wait slice and the process's exit.
  EXPECT_GE(waited_s, 1.0);
  EXPECT_LT(waited_s, 5.0);
}

/// Runs cotrack with extra environment assignments (shell syntax) and its arguments.
cotrack::testing::CommandResult run_with_env(const std::string& env, const std::string& args) {
  const std::string cmd = env + " " + std::string(COTRACK_CLI) + " " + args + " 2>&1";
  cotrack::testing::CommandResult r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) throw std::runtime_error("popen failed");
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) r.output += buf;
  const int raw = ::pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

TEST(Processes, BadInputExitsTwoWithOneLine) {
  LoopbackDomain domain;
  const std::string d = " --domain " + domain.arg() + " --duration 1";
  const std::string uri = "CYCLONEDDS_URI='" + cotrack::testing::loopback_uri() + "'";
  struct Case {
    std::string env, args, expect;
  };
  const std::vector<Case> cases = {
      {"CYCLONEDDS_URI='<CycloneDDS><Domain id=\"any\"><General><NoSuchSetting/></General></Domain></CycloneDDS>'",
       "plant" + d, "CYCLONEDDS_URI: DDS cannot start"},
      {"CYCLONEDDS_URI='file:///nonexistent/cyclonedds.xml'", "leader" + d, "CYCLONEDDS_URI: DDS cannot start"},
      {uri, "leader --domain 233", "--domain: expected a DDS domain id"},
      {uri + " ROS_DOMAIN_ID=seven", "plant --duration 1", "ROS_DOMAIN_ID: expected a DDS domain id"},
      {uri, "plant --robots 1,9" + d, "--robots: robot 9 is not in the scenario"},
      {uri, "plant --cmd-vel Twist" + d, "--cmd-vel: expected twist or twist-stamped"},
      {uri, "plant --robot-prefix 9x" + d, "--robot-prefix"},
      {uri, "plant --rate 0" + d, "--rate"},
      {uri, "leader --duration 0 --domain " + domain.arg(), "--duration"},
      // The network runs the paper's sampled-data laws, every T0.
      {uri, "node --robot 1 --set controller.law=continuous" + d, "controller.law"},
      {uri, "node --robot 1 --set controller.law=kanayama" + d, "controller.law: cotrack node runs a sampled-data law"},
      {uri, "launch --out never-written --set 'controller.trigger={rule: threshold, c0: 0.01}'" + d,
       "controller.trigger: cotrack launch broadcasts at every T0"},
      {uri, "launch --out never-written --kill-node 9@1" + d, "--kill-node: expected ROBOT@SECONDS"},
      {uri, "launch --out never-written --restart-node 2@5" + d, "--restart-node: robot 2's node is restarted"},
      {uri, "plant --lockstep" + d, "--lockstep: lockstep needs the plant to be the clock"},
      {uri, "node --robot 1 --rt-priority 100" + d, "--rt-priority: expected a SCHED_FIFO priority in 1..99"},
      {uri, "launch --out never-written --rt-priority -1" + d, "--rt-priority: expected a SCHED_FIFO priority"},
      {uri, "launch --out never-written --odom-lead 0.01" + d, "--odom-lead: expected seconds in [0, 0.01)"},
      {uri, "launch --out never-written --sim-time --odom-lead 0.002" + d, "--odom-lead: under --sim-time"},
      {uri, "launch --out never-written --rate -5" + d, "--rate: expected a cmd_vel rate"},
      {uri, "launch --out never-written --nodes-per-process 0" + d, "--nodes-per-process: expected auto or a number"},
      {uri, "launch --out never-written --nodes-per-process 2 --kill-node 3@1" + d,
       "--kill-node: a killed node would take the other robots of its process with it"},
      {uri, "node --robots 1-2 --report node.json" + d, "--report: with several --robots the report's name needs {}"},
      {uri, "node --robots 1-9" + d, "--robots: robot 9 is not in the scenario"},
      {uri, "node --robot 1 --control-threads 65" + d, "--control-threads: expected a number of control threads"},
      {uri, "launch --out never-written --control-threads -1" + d, "--control-threads: expected a number"},
      {uri, "node --robot 1 --sched-slice 0.00005" + d, "--sched-slice: expected a time slice in [0.0001, 0.1] s"},
      {uri, "launch --out never-written --sched-slice 0.5" + d, "--sched-slice: expected a time slice"},
      {uri, "leader --control-threads 65" + d, "--control-threads: expected a number of control threads"},
      {uri, "leader --sched-slice 0.2" + d, "--sched-slice: expected a time slice"},
      {uri, "leader --rt-priority 100" + d, "--rt-priority: expected a SCHED_FIFO priority"},
  };
  for (const Case& c : cases) {
    const auto r = run_with_env(c.env, c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.args << "\n" << r.output;
  }
}

// Start-up by readiness (runtime/launch.hpp): with --no-plant and no base on the network, the
// nodes announce themselves but no odometry is ever matched, so the launch gives up after
// --ready-wait naming the bases — not the nodes, which were ready — and writes nothing.
TEST(Processes, ALaunchNamesWhatNeverBecameReadyAndWritesNothing) {
  const LoopbackDomain domain;
  const TempDir dir;
  const auto out = dir.path() / "out";
  const auto start = std::chrono::steady_clock::now();
  const auto r = cotrack::testing::run_command("launch " + kPaperYaml + " --no-plant --sim-time --duration 1 --ready-wait 3 --out " +
                                               out.string() + " --domain " + domain.arg());
  const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("not ready after 3 s: the bases (no odometry of robots 1, 2, 3, 4 on rt/robotI/odom); "
                          "stopped every process (nothing written)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("node 1"), std::string::npos) << "the nodes announced themselves\n" << r.output;
  EXPECT_EQ(r.output.find("leader"), std::string::npos) << "the leader is not started before\n" << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_GE(waited_s, 3.0);
  // Bounded: the 3 s wait, then the processes' start and stop (3.08 s in all, measured here on
  // two cores; 20 s leaves a loaded CI machine 6x that).
  EXPECT_LT(waited_s, 20.0);
}

/// What DDS announces of every writer on the domain (DCPSPublication): topic → type.
class Publications {
 public:
  explicit Publications(const Participant& p)
      : reader_(dds_create_reader(p.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr)) {}
  ~Publications() { dds_delete(reader_); }
  void take() {
    void* samples[64] = {nullptr};
    dds_sample_info_t infos[64];
    for (dds_return_t n; (n = dds_take(reader_, samples, infos, 64, 64)) > 0;) {
      for (dds_return_t i = 0; i < n; ++i)
        if (infos[i].valid_data) {
          const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
          seen[e->topic_name] = e->type_name;
        }
      dds_return_loan(reader_, samples, n);
    }
  }
  std::map<std::string, std::string> seen;

 private:
  dds_entity_t reader_;
};

// Bases bound as real ones are (runtime/ros_bindings.hpp): robot 1 in namespace tb3_0, taking
// Twist, with TurtleBot3's base_footprint; the others TwistStamped (the file's runtime.ros, set
// here with --set). DDS shows each robot's topics under its namespace with its type, an
// independent reader sees the commands' stamps and frames and the odometry's REP 105 frames,
// and the network run is the default bindings' to rounding: both in the world frame, where the
// launch compares them with `cotrack run` (tests/launch: the naive hold, to 1e-9 m).
TEST(Processes, ALaunchOfNamespacedBasesUsesTheBoundTopicsTypesAndFrames) {
  LoopbackDomain domain;
  TempDir dir;
  const Participant p(domain.id());
  Publications pubs(p);
  Reader<wire::Twist> twist(p, "rt/tb3_0/cmd_vel", QosProfile::subscribe_best_effort(1000));
  Reader<wire::TwistStamped> stamped(p, "rt/robot2/cmd_vel", QosProfile::subscribe_best_effort(1000));
  Reader<wire::Odometry> odom(p, "rt/tb3_0/odom", QosProfile::subscribe_best_effort(1000));
  const std::vector<std::string> common{"--domain", domain.arg(), "--sim-time", "--duration", "4", "--rate", "25",
                                        "--real-time-factor", "0", "--nodes-per-process", "1"};
  auto launch = [&](const std::string& name, std::vector<std::string> sets) {
    std::vector<std::string> argv{COTRACK_CLI, "launch", kPaperYaml, "--out", (dir.path() / name).string()};
    argv.insert(argv.end(), common.begin(), common.end());
    for (const std::string& set : sets) argv.insert(argv.end(), {"--set", set});
    ChildProcess run(argv, dir.path() / (name + ".log"));
    std::vector<wire::Twist> twists;
    std::vector<wire::TwistStamped> stamps;
    std::vector<wire::Odometry> odoms;
    EXPECT_TRUE(wait_for([&] {
      pubs.take();
      for (auto& m : twist.take()) twists.push_back(m.message);
      for (auto& m : stamped.take()) stamps.push_back(m.message);
      for (auto& m : odom.take()) odoms.push_back(m.message);
      return !run.running();
    }, 180s)) << run.log();
    EXPECT_EQ(run.poll(), 0) << run.log();
    return std::make_tuple(twists, stamps, odoms, run.log());
  };
  const auto [twists, stamps, odoms, log] =
      launch("bound", {"robots[0].ros.namespace=tb3_0", "robots[0].ros.cmd_vel.type=twist",
                       "robots[0].ros.base_frame=tb3_0/base_footprint", "runtime.ros.cmd_vel.type=twist-stamped"});
  EXPECT_EQ(pubs.seen["rt/tb3_0/cmd_vel"], "geometry_msgs::msg::dds_::Twist_");
  EXPECT_EQ(pubs.seen["rt/tb3_0/odom"], "nav_msgs::msg::dds_::Odometry_");
  EXPECT_EQ(pubs.seen["rt/tb3_0/cotrack/broadcast"], "cotrack_msgs::msg::dds_::Broadcast_");
  for (int i = 2; i <= 4; ++i) {
    const std::string ns = "rt/robot" + std::to_string(i);
    EXPECT_EQ(pubs.seen[ns + "/cmd_vel"], "geometry_msgs::msg::dds_::TwistStamped_") << i;
    EXPECT_EQ(pubs.seen[ns + "/odom"], "nav_msgs::msg::dds_::Odometry_") << i;
  }
  EXPECT_FALSE(pubs.seen.count("rt/robot1/cmd_vel")) << "robot 1 is bound elsewhere";
  EXPECT_FALSE(pubs.seen.count("rt/robot1/odom"));
  // 4 s at 25 Hz: about 100 commands each way (the lockstep clock loses none).
  EXPECT_GE(twists.size(), 100u);
  ASSERT_GE(stamps.size(), 100u);
  std::int64_t last = -1;
  for (const wire::TwistStamped& c : stamps) {
    EXPECT_EQ(c.header.frame_id, "robot2/base_link");
    const std::int64_t t = nanoseconds_of(c.header.stamp);
    EXPECT_GT(t, 0) << "the fleet clock's now (sim time)";
    EXPECT_GE(t, last);
    last = t;
  }
  ASSERT_FALSE(odoms.empty());
  for (const wire::Odometry& o : odoms) {
    EXPECT_EQ(o.header.frame_id, "tb3_0/odom");
    EXPECT_EQ(o.child_frame_id, "tb3_0/base_footprint");
  }
  const PlanarOdometry first = *planar_of(odoms.front());  // where it booted: zero
  EXPECT_EQ(std::make_tuple(first.x, first.y, first.yaw), std::make_tuple(0.0, 0.0, 0.0));
  const std::string node1 = cotrack::testing::slurp(dir.path() / "bound" / "logs" / "node-1.log");
  EXPECT_NE(node1.find("robot 1: tb3_0/odom stands in the world at"), std::string::npos) << node1 << log;

  const auto plain = launch("default", {});
  auto deviation = [&](const std::string& name) {
    const auto j = nlohmann::json::parse(cotrack::testing::slurp(dir.path() / name / "summary.json"));
    return j["launch"]["deviation_from_simulation_m"].get<double>();
  };
  const double bound = deviation("bound"), default_bindings = deviation("default");
  EXPECT_GT(default_bindings, 1e-4);  // the naive hold's ripple (tests/launch)
  // Both lockstep runs are exact arcs of the same commands; only the frames' rounding differs
  // (odometry through an origin and back: ~1e-16 relative), far below 1e-9 m.
  EXPECT_NEAR(bound, default_bindings, 1e-9) << std::get<3>(plain);
}

// A base that names its odometry's frame otherwise than the binding says (here "world" where
// REP 105's default expects base1/odom): the node refuses every such message, counts them in
// its report, logs the first once with the topic and both frames, and without a pose it may
// use commands nothing but zero. Its cmd_vel goes where `--ros-args -r` remapped it, resolved
// in the robot's namespace as ROS 2 resolves a relative name.
TEST(Processes, ANodeRefusesPosesInAnotherFrameAndSendsItsCommandsWhereTheyAreRemapped) {
  LoopbackDomain domain;
  TempDir dir;
  const std::string scenario = (dir.path() / "one.yaml").string();
  {
    std::ofstream f(scenario);
    f << "name: one\n"
         "leader: {pose: [0, 0, 0], v: 0.5, omega: 0}\n"
         "robots:\n"
         "  - {id: 1, pose: [0, -1, 0], offset: [0, -1], ros: {namespace: base1}}\n"
         "graph: {edges: [[0, 1]]}\n"
         "controller: {law: sampled, kv: 1, komega: 1, period: 0.04}\n"
         "simulation: {t_final: 5}\n";
  }
  const Participant p(domain.id());
  Writer<wire::Odometry> odom(p, "rt/base1/odom", QosProfile::publish_default());
  Reader<wire::Twist> remapped(p, "rt/base1/diff_drive_controller/cmd_vel", QosProfile::subscribe_best_effort(1000));
  Reader<wire::Twist> unmapped(p, "rt/base1/cmd_vel", QosProfile::subscribe_best_effort(1000));
  const std::string report = (dir.path() / "node.json").string();
  ChildProcess leader({COTRACK_CLI, "leader", scenario, "--domain", domain.arg(), "--start-delay", "0.5", "--duration", "3"},
                      dir.path() / "leader.log");
  ChildProcess node({COTRACK_CLI, "node", scenario, "--robot", "1", "--domain", domain.arg(), "--duration", "2",
                     "--report", report, "--ros-args", "-r", "cmd_vel:=diff_drive_controller/cmd_vel", "--"},
                    dir.path() / "node.log");
  std::vector<wire::Twist> commands;
  std::size_t sent = 0;
  ASSERT_TRUE(wait_for([&] {
    odom.write(odometry_of({0, 0, 0}, {}, time_from_nanoseconds(system_now_ns()), "world", "base1/base_link"));
    ++sent;
    for (auto& m : remapped.take()) commands.push_back(m.message);
    std::this_thread::sleep_for(10ms);
    return !node.running();
  }, 60s)) << node.log();
  EXPECT_EQ(node.poll(), 0) << node.log();
  const std::string log = node.log();
  const std::string refusal = "robot 1: refused a pose on /base1/odom in frame 'world': expected 'base1/odom'";
  const std::size_t first = log.find(refusal);
  ASSERT_NE(first, std::string::npos) << log;
  EXPECT_EQ(log.find(refusal, first + 1), std::string::npos) << "said once: " << log;
  const auto r = nlohmann::json::parse(cotrack::testing::slurp(report));
  // Every message the node took was refused: none used, all counted (it takes them from its
  // start on, so fewer than the test sent, but most of 2.5 s at 100 Hz).
  EXPECT_GT(r["pose_wrong_frame"].get<std::uint64_t>(), 100u) << r.dump();
  EXPECT_LE(r["pose_wrong_frame"].get<std::uint64_t>(), sent);
  EXPECT_EQ(r["pose_without_origin"].get<std::uint64_t>(), 0u);
  // Without a pose it may use, the node never latches and commands nothing but the zero it
  // sends before t_0 (runtime/node_process.hpp): the base stands still.
  EXPECT_EQ(r["samples"].get<std::uint64_t>(), 0u) << r.dump();
  ASSERT_GE(commands.size(), 1u) << log;
  for (const wire::Twist& c : commands) EXPECT_EQ(std::make_tuple(c.linear.x, c.angular.z), std::make_tuple(0.0, 0.0));
  EXPECT_TRUE(unmapped.take().empty());
  EXPECT_EQ(unmapped.matched_writers(), 0u);
  leader.stop();
}

TEST(Processes, HelpTeachesTheWireFormat) {
  for (const char* cmd : {"plant", "leader"}) {
    const auto r = cotrack::testing::run_command(std::string(cmd) + " --help");
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.output.find("Examples:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("CYCLONEDDS_URI"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--domain"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace cotrack::runtime
