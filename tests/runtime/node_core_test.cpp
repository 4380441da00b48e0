// The node's logic without a transport: a fleet of NodeCores on one in-process clock, each
// base integrating its latest command exactly (advance_along_arc), odometry at 100 Hz.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "cotrack/io/scenario_file.hpp"
#include "cotrack/model/arc.hpp"
#include "cotrack/model/drive.hpp"
#include "cotrack/runtime/node_core.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/leader_path.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack {
namespace {

struct FleetRun {
  std::vector<Pose> final_world;  // leader first
  std::vector<Pose> recorded_world;  // at `record_at`
  std::vector<NodeStats> stats;
  std::vector<std::vector<NodeEvent>> events;
};

/// Runs the nodes in lock-step with a 1 ms tick (the fleet's clock); messages arrive at the
/// next tick. `kill` silences robot `killed` on [kill_from, kill_to).
FleetRun run_fleet(const Scenario& s, double rate_hz, NodeOptions base = {}, int killed = 0, double kill_from = 0,
                   double kill_to = 0, double record_at = -1) {
  const int n = s.num_robots();
  const double tick = 1e-3, odom_period = 0.01;
  std::vector<std::optional<NodeCore>> nodes(static_cast<std::size_t>(n + 1));
  auto start = [&](int i) {
    NodeOptions o = base;
    o.command_rate_hz = rate_hz;
    nodes[static_cast<std::size_t>(i)].emplace(s, i, o);
  };
  for (int i = 1; i <= n; ++i) start(i);
  std::vector<Pose> world(static_cast<std::size_t>(n + 1));
  std::vector<Velocity> cmd(static_cast<std::size_t>(n + 1));
  world[0] = s.leader.initial_pose();
  for (int i = 1; i <= n; ++i) world[static_cast<std::size_t>(i)] = s.robots[static_cast<std::size_t>(i - 1)].initial_pose;
  FleetRun out;
  out.events.resize(static_cast<std::size_t>(n + 1));
  const auto steps = static_cast<std::int64_t>(std::llround(s.simulation.t_final_s / tick));
  for (std::int64_t m = 0; m <= steps; ++m) {
    const double t = static_cast<double>(m) * tick;
    const bool odom_now = m % static_cast<std::int64_t>(std::llround(odom_period / tick)) == 0;
    const bool leader_sample = m % static_cast<std::int64_t>(std::llround(s.controller.period_s / tick)) == 0;
    std::vector<BroadcastMessage> next_wire;  // this tick's broadcasts
    if (leader_sample) next_wire.push_back(message_of(0, std::llround(t / s.controller.period_s), t, world[0]));
    for (int i = 1; i <= n; ++i) {
      auto& node = nodes[static_cast<std::size_t>(i)];
      const bool dead = i == killed && t >= kill_from && t < kill_to;
      if (dead) {
        node.reset();
        continue;
      }
      if (!node) start(i);  // restarted: rejoins from its odometry
      if (odom_now) node->on_odometry(t, world[static_cast<std::size_t>(i)], t);
      const NodeStep st = node->poll(t);
      if (st.broadcast) next_wire.push_back(*st.broadcast);
      if (st.command) cmd[static_cast<std::size_t>(i)] = *st.command;
    }
    // The broadcasts of this tick arrive within it (a loopback network is far faster than
    // the 1 ms tick); the nodes that gathered them latch at once.
    for (int i = 1; i <= n; ++i) {
      auto& node = nodes[static_cast<std::size_t>(i)];
      if (!node) continue;
      for (const BroadcastMessage& b : next_wire) node->on_broadcast(b, t);
      const NodeStep st = node->poll(t);
      if (st.command) cmd[static_cast<std::size_t>(i)] = *st.command;
      for (const NodeEvent& e : node->take_events()) out.events[static_cast<std::size_t>(i)].push_back(e);
    }
    if (t == record_at) out.recorded_world = world;
    if (m == steps) break;
    // The bases apply their latest command over the tick; the leader follows its reference.
    world[0] = advance_along_leader(s.leader, world[0], t, t + tick);
    for (int i = 1; i <= n; ++i) {  // through its drive's wheel limits, as a base does
      const std::optional<DriveSpec>& drive = s.robots[static_cast<std::size_t>(i - 1)].drive;
      const Velocity& u = cmd[static_cast<std::size_t>(i)];
      world[static_cast<std::size_t>(i)] = advance_along_arc(world[static_cast<std::size_t>(i)], drive ? apply_drive(*drive, u).applied : u, tick);
    }
  }
  out.final_world = world;
  for (int i = 1; i <= n; ++i)
    out.stats.push_back(nodes[static_cast<std::size_t>(i)] ? nodes[static_cast<std::size_t>(i)]->stats() : NodeStats{});
  return out;
}

double deviation(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::hypot(a[i].x - b[i].x, a[i].y - b[i].y));
  return d;
}

double formation_error(const Scenario& s, const std::vector<Pose>& w) {
  double e = 0;
  for (int i = 1; i <= s.num_robots(); ++i) {
    const Offset& o = s.robots[static_cast<std::size_t>(i - 1)].offset;
    e = std::max(e, std::hypot(w[static_cast<std::size_t>(i)].x - o.px - w[0].x, w[static_cast<std::size_t>(i)].y - o.py - w[0].y));
  }
  return e;
}

Scenario paper(double t_final) {
  Scenario s = testing::paper_scenario(Law::sampled);
  s.simulation.t_final_s = t_final;
  s.simulation.output_period_s = t_final;
  return s;
}

TEST(NodeCore, AFleetOfNodesReproducesTheInProcessLawAndConvergesWithTheCommandRate) {
  const Scenario s = paper(6.0);
  const std::vector<Pose> in_process = simulate_poses_at(s, 6.0);
  const FleetRun at50 = run_fleet(s, 50.0), at250 = run_fleet(s, 250.0);
  const double d50 = deviation(at50.final_world, in_process), d250 = deviation(at250.final_world, in_process);
  // A base holds v0, ω0 for 1/rate: the naive hold's ripple at a finer grain, O(1/rate).
  EXPECT_LT(d50, 0.05) << d50;
  EXPECT_LT(d250, d50 / 2.5) << d250 << " vs " << d50;
  for (const NodeStats& st : at50.stats) {
    EXPECT_EQ(st.samples, 151u);         // t_k = 0.04 k ≤ 6
    EXPECT_EQ(st.gathered_all, st.samples);  // every neighbour's sample k is in before the latch
    EXPECT_EQ(st.own_pose_advanced, 0u);  // odometry at 100 Hz is stamped at every t_k
  }
}

TEST(NodeCore, LossAtTheReceiveStepIsTheSimulatorsLossModel) {
  // The receive step draws on the simulator's channel with the same key (sender, receiver,
  // k): with the same seed the nodes lose exactly the simulator's messages. What remains is
  // the gather: a node cannot know a message is lost, so at a sample with a loss it waits the
  // whole gather g before it latches, and its base holds the previous command meanwhile. That costs
  // O(g), and the network run tends to the simulator's loss model as g → 0.
  Scenario s = paper(6.0);
  NodeOptions o;
  o.receive_channel.loss_model = LossModel::bernoulli;
  o.receive_channel.loss_probability = 0.3;
  o.seed = s.seed = 4;
  // The simulator's loss model keeps a neighbour's last message however old; a node's
  // stale_after (3·T0) would drop a neighbour after 4 losses in a row.
  s.runtime.stale_after_s = HUGE_VAL;
  Scenario lossy = s;
  lossy.imperfections.network = o.receive_channel;
  const std::vector<Pose> predicted = simulate_poses_at(lossy, 6.0);
  std::vector<double> gap;
  for (double gather : {0.004, 0.001}) {
    s.runtime.gather_s = gather;
    const FleetRun run = run_fleet(s, 1000.0, o);
    std::uint64_t dropped = 0, received = 0;
    for (const NodeStats& st : run.stats) dropped += st.dropped, received += st.received;
    const double n = static_cast<double>(dropped + received);
    EXPECT_NEAR(static_cast<double>(dropped) / n, 0.3, 4 * std::sqrt(0.3 * 0.7 / n));
    gap.push_back(deviation(run.final_world, predicted));
  }
  EXPECT_LT(gap[1], gap[0] / 2.5) << gap[1] << " vs " << gap[0];  // O(g)
  // …and the loss itself moves the fleet far more than the gather does.
  EXPECT_GT(deviation(predicted, simulate_poses_at(paper(6.0), 6.0)), 5 * gap[1]);
}

TEST(NodeCore, AKilledNodeIsReportedStaleAndTheFormationRecoversAfterItsRestart) {
  const Scenario s = paper(30.0);
  const FleetRun run = run_fleet(s, 50.0, {}, 3, 10.0, 15.0, 15.0);
  // Robot 4 hears robot 3 (edge 3 → 4): it reports the stale edge 3·T0 after the kill, then
  // its recovery once robot 3 broadcasts again.
  bool stale = false, recovered = false;
  for (const NodeEvent& e : run.events[4]) {
    stale = stale || (e.kind == NodeEvent::Kind::stale && e.neighbour == 3 && e.t_s > 10.1 && e.t_s < 10.2);
    recovered = recovered || (e.kind == NodeEvent::Kind::recovered && e.neighbour == 3 && e.t_s >= 15.0);
  }
  EXPECT_TRUE(stale);
  EXPECT_TRUE(recovered);
  const double at_restart = formation_error(s, run.recorded_world), at_end = formation_error(s, run.final_world);
  EXPECT_GT(at_restart, 0.5);  // robot 3 drove on its last command for 5 s
  // The paper's loop decays at about 0.12 /s (`cotrack run`: decay rate): 15 s after the
  // restart the error is down by e^{-1.8} ≈ 1/6.
  EXPECT_LT(at_end, at_restart / 5);
}

TEST(NodeCore, TheCommandDueAtTkGoesOutAtTheLatchWithSampleKsFeedback) {
  // A command due while the node gathers would carry sample k−1's feedback and be replaced at
  // the latch a moment later: it is sent at the latch instead, and the node sleeps to the
  // gather's end, not to the command instant already past.
  const Scenario s = paper(1.0);
  NodeCore node(s, 1);
  auto hear_all = [&](std::int64_t k, double t) {
    for (const InNeighbour& nb : s.graph.in_neighbours(1))
      node.on_broadcast(message_of(nb.j, k, t, nb.j == 0 ? s.leader.initial_pose() : s.robots[static_cast<std::size_t>(nb.j - 1)].initial_pose), t);
  };
  node.on_odometry(0.0, s.robots[0].initial_pose, 0.0);
  ASSERT_TRUE(node.poll(0.0).broadcast);
  hear_all(0, 0.0001);
  ASSERT_TRUE(node.poll(0.0001).latched);
  ASSERT_TRUE(node.poll(0.02).command);  // the command rate (50 Hz) between samples
  node.on_odometry(0.04, s.robots[0].initial_pose, 0.04);
  NodeStep st = node.poll(0.04);  // t_1: a command is due as well
  ASSERT_TRUE(st.broadcast);
  EXPECT_FALSE(st.command);
  EXPECT_TRUE(node.gathering());
  EXPECT_DOUBLE_EQ(node.next_wakeup_s(), 0.04 + 0.004);  // the gather's end (T0/10)
  const std::uint64_t commands = node.stats().commands;
  hear_all(1, 0.0405);
  st = node.poll(0.0405);
  EXPECT_TRUE(st.latched);
  ASSERT_TRUE(st.command);
  EXPECT_EQ(node.stats().commands, commands + 1);
  EXPECT_DOUBLE_EQ(node.next_wakeup_s(), 0.06);  // then the command rate again
}

// At the fleet's start every robot is at rest until its first command, so its pose at t_0 is
// its pose before t_0: sample 0's broadcast goes out start_lead_s ahead, stamped t_0, and the
// first latch, at t_0, waits for nothing. What it latches and commands is exactly what a node
// broadcasting at t_0 latches and commands from the same messages.
TEST(NodeCore, AtTheStartSampleZerosBroadcastGoesOutAheadStampedT0AndTheFirstLatchWaitsForNothing) {
  const Scenario s = paper(1.0);
  NodeOptions ahead;
  ahead.start_lead_s = 0.02;
  NodeCore early(s, 2, ahead), on_time(s, 2);  // robot 2 hears robot 1 only
  for (NodeCore* n : {&early, &on_time}) n->on_odometry(-0.05, s.robots[1].initial_pose, -0.05);
  EXPECT_FALSE(early.poll(-0.05).broadcast);
  EXPECT_DOUBLE_EQ(early.next_wakeup_s(), -0.02);
  const NodeStep sent = early.poll(-0.02);
  ASSERT_TRUE(sent.broadcast);
  EXPECT_EQ(sent.broadcast->k, 0);
  EXPECT_EQ(sent.broadcast->sent_at_s, 0.0);  // stamped t_0
  EXPECT_FALSE(sent.command);                  // the base stays at rest until t_0
  EXPECT_FALSE(early.gathering());
  EXPECT_FALSE(on_time.poll(-0.02).broadcast);  // without a lead: nothing before t_0
  const BroadcastMessage from_1 = message_of(1, 0, 0.0, shift_by_offset(s.robots[0].initial_pose, s.robots[0].offset));
  early.on_broadcast(from_1, -0.015);
  const NodeStep first = early.poll(0.0);
  EXPECT_FALSE(first.broadcast);  // already out: not sent twice
  EXPECT_TRUE(first.latched);
  ASSERT_TRUE(first.command);
  ASSERT_EQ(early.stats().latch_lag_s.size(), 1u);
  EXPECT_EQ(early.stats().latch_lag_s[0], 0.0);
  EXPECT_EQ(early.stats().gathered_all, 1u);
  EXPECT_TRUE(early.stats().sample_0_sent_ahead);
  EXPECT_EQ(early.stats().first_latch_wait_s, 0.0);
  // The node without a lead broadcasts the same message at t_0 and, given robot 1's, commands
  // the same velocity.
  const NodeStep at_t0 = on_time.poll(0.0);
  ASSERT_TRUE(at_t0.broadcast);
  EXPECT_EQ(at_t0.broadcast->pose.x, sent.broadcast->pose.x);
  EXPECT_EQ(at_t0.broadcast->pose.y, sent.broadcast->pose.y);
  EXPECT_EQ(at_t0.broadcast->pose.theta, sent.broadcast->pose.theta);
  on_time.on_broadcast(from_1, 0.0);
  const NodeStep latched = on_time.poll(0.0);
  EXPECT_FALSE(on_time.stats().sample_0_sent_ahead);
  ASSERT_TRUE(latched.latched && latched.command);
  EXPECT_EQ(first.command->v, latched.command->v);
  EXPECT_EQ(first.command->omega, latched.command->omega);
  // Without the lead, a first latch whose neighbour's message comes 0.3 ms after t_0 waits
  // that long.
  NodeCore waits(s, 2);
  waits.on_odometry(-0.05, s.robots[1].initial_pose, -0.05);
  ASSERT_TRUE(waits.poll(0.0).broadcast);
  waits.on_broadcast(from_1, 0.0003);
  ASSERT_TRUE(waits.poll(0.0003).latched);
  EXPECT_DOUBLE_EQ(waits.stats().first_latch_wait_s, 0.0003);
}

// The leader's broadcasts go out ahead of their instants (runtime/leader_process.hpp), and a
// neighbour may run ahead of a stalled node: a message of a sample the node has not reached is
// held until it has, so a latch never uses a pose from after its own t_k.
TEST(NodeCore, AMessageOfASampleNotReachedYetIsHeldUntilItsSample) {
  const Scenario s = paper(1.0);
  NodeCore node(s, 2), reference(s, 2);  // robot 2 hears robot 1 only
  const Pose p1 = shift_by_offset(s.robots[0].initial_pose, s.robots[0].offset);
  const Pose moved{p1.x + 0.2, p1.y - 0.1, p1.theta + 0.05};
  for (NodeCore* n : {&node, &reference}) {
    n->on_odometry(0.0, s.robots[1].initial_pose, 0.0);
    ASSERT_TRUE(n->poll(0.0).broadcast);  // sample 0 taken: now gathering it
    n->on_broadcast(message_of(1, 0, 0.0, p1), 0.0001);
  }
  // Robot 1's sample 1 comes while robot 2 still gathers sample 0 (it stalled): held.
  node.on_broadcast(message_of(1, 1, 0.04, moved), 0.0001);
  const NodeStep a = node.poll(0.0001), b = reference.poll(0.0001);
  ASSERT_TRUE(a.latched && b.latched && a.command && b.command);
  EXPECT_EQ(a.command->v, b.command->v);  // sample 0 latched with robot 1's sample 0 only
  EXPECT_EQ(a.command->omega, b.command->omega);
  EXPECT_EQ(node.stats().received, 1u);  // the early one is not received yet
  // At t_1 it is robot 1's sample 1, delivered once the node reaches it: the latch needs no wait.
  node.on_odometry(0.04, s.robots[1].initial_pose, 0.04);
  const NodeStep at_1 = node.poll(0.04);
  ASSERT_TRUE(at_1.broadcast);
  EXPECT_TRUE(at_1.latched);
  EXPECT_EQ(node.stats().received, 2u);
  EXPECT_EQ(node.stats().gathered_all, 2u);
}

// A node that stalled past a whole sample skips to the current one; the messages of that
// sample, which came during the stall and were held as not reached yet, are handed over at once
// and its latch misses nothing.
TEST(NodeCore, ANodeThatSkipsToTheCurrentSampleLatchesItWithTheMessagesHeldForIt) {
  const Scenario s = paper(1.0);
  NodeCore node(s, 2);  // robot 2 hears robot 1 only
  const Pose p1 = shift_by_offset(s.robots[0].initial_pose, s.robots[0].offset);
  node.on_odometry(0.0, s.robots[1].initial_pose, 0.0);
  ASSERT_TRUE(node.poll(0.0).broadcast);
  node.on_broadcast(message_of(1, 0, 0.0, p1), 0.0001);
  ASSERT_TRUE(node.poll(0.0001).latched);
  // Stalled until 0.125 s, past t_3 and its gather: robot 1's samples 1–3 are taken together.
  node.on_odometry(0.12, s.robots[1].initial_pose, 0.125);
  for (std::int64_t k = 1; k <= 3; ++k) node.on_broadcast(message_of(1, k, 0.04 * static_cast<double>(k), p1), 0.125);
  const NodeStep st = node.poll(0.125);
  ASSERT_TRUE(st.broadcast);
  EXPECT_EQ(st.broadcast->k, 3);
  EXPECT_TRUE(st.latched);
  EXPECT_EQ(node.stats().missed, 0u);
  EXPECT_EQ(node.stats().gathered_all, 2u);
  const std::vector<NodeEvent> events = node.take_events();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().kind, NodeEvent::Kind::skipped_samples);
  EXPECT_EQ(events.front().count, 2);
}

// Misses are counted per in-neighbour too, so a report says which link was late.
TEST(NodeCore, MissesAreCountedPerInNeighbour) {
  const Scenario s = paper(1.0);
  NodeCore node(s, 3);  // robot 3 hears robots 2 and 1
  node.on_odometry(0.0, s.robots[2].initial_pose, 0.0);
  ASSERT_TRUE(node.poll(0.0).broadcast);
  node.on_broadcast(message_of(2, 0, 0.0, shift_by_offset(s.robots[1].initial_pose, s.robots[1].offset)), 0.001);
  EXPECT_FALSE(node.poll(0.001).latched);  // robot 1's is still expected
  ASSERT_TRUE(node.poll(0.004).latched);   // the gather's end (T0/10)
  std::map<int, std::uint64_t> by;
  for (const auto& [j, count] : node.stats().missed_by_neighbour) by[j] = count;
  EXPECT_EQ(by.size(), 2u);
  EXPECT_EQ(by[1], 1u);
  EXPECT_EQ(by[2], 0u);
  EXPECT_EQ(node.stats().missed, 1u);
}

// A gather gives the network `runtime.gather` (T0/10 = 4 ms) of the node's own time: a node
// that sees the deadline late (its process, or the machine, stood still, and so did the threads
// that deliver its messages) waits once more, as long as it was late and at most one gather.
TEST(NodeCore, AGatherWhoseDeadlineTheNodeSawLateIsGivenTheLatenessBackOnce) {
  const Scenario s = paper(1.0);
  NodeOptions late;
  late.late_wake_s = 1e-3;
  NodeCore node(s, 2, late), plain(s, 2);  // robot 2 hears robot 1 only
  const Pose p1 = shift_by_offset(s.robots[0].initial_pose, s.robots[0].offset);
  for (NodeCore* n : {&node, &plain}) {
    n->on_odometry(0.0, s.robots[1].initial_pose, 0.0);
    ASSERT_TRUE(n->poll(0.0).broadcast);
  }
  // Woken at 7 ms, 3 ms after the deadline (4 ms), robot 1's sample 0 not in: the plain node
  // latches with a miss; the other waits until 7 + 3 = 10 ms.
  EXPECT_TRUE(plain.poll(0.007).latched);
  EXPECT_EQ(plain.stats().missed, 1u);
  EXPECT_FALSE(node.poll(0.007).latched);
  EXPECT_EQ(node.stats().gathers_extended, 1u);
  EXPECT_DOUBLE_EQ(node.next_wakeup_s(), 0.010);
  node.on_broadcast(message_of(1, 0, 0.0, p1), 0.0075, 0.0002);
  ASSERT_TRUE(node.poll(0.0075).latched);
  EXPECT_EQ(node.stats().missed, 0u);
  // The late one reaches the plain node after its latch: counted, with its write time.
  plain.on_broadcast(message_of(1, 0, 0.0, p1), 0.0075, 0.0002);
  EXPECT_EQ(plain.stats().late_arrivals, 1u);
  ASSERT_EQ(plain.stats().late_written_s.size(), 1u);
  EXPECT_DOUBLE_EQ(plain.stats().late_written_s[0], 0.0002);
  // Sample 1: woken 30 ms after its deadline (44 ms): given one gather (4 ms) back, not 30,
  // and only once — the deadline seen late again at 50 ms latches.
  node.on_odometry(0.04, s.robots[1].initial_pose, 0.04);
  ASSERT_TRUE(node.poll(0.04).broadcast);
  EXPECT_FALSE(node.poll(0.074).latched);
  EXPECT_DOUBLE_EQ(node.next_wakeup_s(), 0.078);
  EXPECT_TRUE(node.poll(0.080).latched);
  EXPECT_EQ(node.stats().gathers_extended, 2u);
  EXPECT_EQ(node.stats().missed, 1u);
  // A wake-up within late_wake_s of the deadline is on time: no extension.
  node.on_odometry(0.08, s.robots[1].initial_pose, 0.08);
  ASSERT_TRUE(node.poll(0.081).broadcast);
  EXPECT_TRUE(node.poll(0.0845).latched);
  EXPECT_EQ(node.stats().gathers_extended, 2u);
}

TEST(NodeCore, OnlyARobotAtRestBeforeTheStartSendsAhead) {
  const Scenario s = paper(2.0);
  NodeOptions ahead;
  ahead.start_lead_s = 0.02;
  // Without odometry in the window it cannot know its pose: it broadcasts at t_0, as usual.
  NodeCore blind(s, 2, ahead);
  EXPECT_FALSE(blind.poll(-0.01).broadcast);
  blind.on_odometry(0.0, s.robots[1].initial_pose, 0.0);
  EXPECT_TRUE(blind.poll(0.0).broadcast);
  // A node (re)started after the start joins at the fleet's next sample, moving: nothing ahead.
  NodeCore late(s, 2, ahead);
  late.on_odometry(0.99, s.robots[1].initial_pose, 0.99);
  EXPECT_FALSE(late.poll(0.99).broadcast);
  const NodeStep st = late.poll(1.0);
  ASSERT_TRUE(st.broadcast);
  EXPECT_EQ(st.broadcast->k, 25);
}

TEST(NodeCore, WithoutOdometryANodeStopsSafely) {
  Scenario s = paper(1.0);
  NodeCore node(s, 1);
  node.on_odometry(0.0, s.robots[0].initial_pose, 0.0);
  NodeStep st = node.poll(0.0);
  ASSERT_TRUE(st.broadcast);
  st = node.poll(0.004);  // the gather (T0/10) is over: latched without the leader
  EXPECT_TRUE(st.latched);
  ASSERT_TRUE(st.command);
  EXPECT_NE(st.command->v, 0.0);
  st = node.poll(0.5);  // no odometry for 0.5 s > 5·T0
  ASSERT_TRUE(st.command);
  EXPECT_EQ(st.command->v, 0.0);
  EXPECT_EQ(st.command->omega, 0.0);
  bool said = false;
  for (const NodeEvent& e : node.take_events()) said = said || e.kind == NodeEvent::Kind::odom_timeout;
  EXPECT_TRUE(said);
}

}  // namespace
}  // namespace cotrack

namespace cotrack {
namespace {

// A neighbour's message can be finite and still absurd: a pose of 1e308 m passes every
// finiteness check, but the law's sums of such poses command about -1.3e308 m/s (measured
// before the bound existed). A node ignores and counts it, as a non-finite one.
TEST(NodeCore, ANeighbourWithAbsurdButFiniteNumbersIsIgnored) {
  Scenario s = paper(1.0);
  auto first_command = [&](std::optional<Pose> from_4) {
    NodeCore node(s, 1);  // robot 1 hears the leader (0) and robot 4
    node.on_odometry(0.0, s.robots[0].initial_pose, 0.0);
    EXPECT_TRUE(node.poll(0.0).broadcast);
    node.on_broadcast(message_of(0, 0, 0.0, s.leader.initial_pose()), 0.0);
    if (from_4) node.on_broadcast(message_of(4, 0, 0.0, *from_4), 0.0);
    const NodeStep st = node.poll(0.004);  // the gather's end (T0/10): latched either way
    EXPECT_TRUE(st.latched && st.command);
    return std::make_pair(st.command.value_or(Velocity{}), node.stats().ignored);
  };
  const auto [without, ignored_without] = first_command(std::nullopt);
  const auto [absurd, ignored_absurd] = first_command(Pose{1e308, -1e308, 1e308});
  EXPECT_EQ(ignored_without, 0u);
  EXPECT_EQ(ignored_absurd, 1u);
  EXPECT_TRUE(std::isfinite(absurd.v) && std::isfinite(absurd.omega));
  EXPECT_EQ(absurd.v, without.v);  // as if robot 4 had not spoken
  EXPECT_EQ(absurd.omega, without.omega);
  const auto [just_inside, ignored_inside] = first_command(Pose{kAbsurdPosition_m, 0.0, 0.0});
  EXPECT_EQ(ignored_inside, 0u);  // the bound is inclusive: 10^7 m is still a pose
  EXPECT_NE(just_inside.v, without.v);
}

}  // namespace
}  // namespace cotrack

namespace cotrack {
namespace {

// The plausibility rules (runtime/plausibility.hpp) on a fleet of nodes: TurtleBot3 bases whose
// wheels saturate for the first seconds (the law asks for far more than 0.22 m/s) — every
// broadcast is its sender's real pose, none is refused.
TEST(NodeCore, AFleetOnSaturatingDrivesNeverTripsThePlausibilityRules) {
  const Scenario s = load_scenario_file(std::string(COTRACK_SOURCE_DIR) + "/scenarios/turtlebot3.yaml",
                                        {"simulation.t_final=20"});
  const FleetRun run = run_fleet(s, 10.0);
  std::uint64_t received = 0;
  for (const NodeStats& st : run.stats) {
    EXPECT_EQ(st.refused_ahead, 0u);
    EXPECT_EQ(st.refused_jump, 0u);
    received += st.received;
  }
  EXPECT_GT(received, 4u * 190u);  // 200 samples, each robot hears at least one neighbour
}

// A forged broadcast: robot 2's sender id, an index far ahead, or a pose robot 2's drive could
// not have reached since its last one. Both refused and counted; the genuine ones are received.
TEST(NodeCore, AForgedBroadcastAheadOrJumpingIsRefusedAndCounted) {
  const Scenario s = load_scenario_file(std::string(COTRACK_SOURCE_DIR) + "/scenarios/turtlebot3.yaml");
  NodeCore node(s, 3);  // robot 3 hears robots 1 and 2
  const Pose p2 = shift_by_offset(s.robots[1].initial_pose, s.robots[1].offset);
  node.on_odometry(0.0, s.robots[2].initial_pose, 0.0);
  ASSERT_TRUE(node.poll(0.0).broadcast);
  node.on_broadcast(message_of(2, 0, 0.0, p2), 0.001);
  EXPECT_EQ(node.stats().received, 1u);
  node.on_broadcast(message_of(2, 1000000, 0.0, p2), 0.001);  // a million samples ahead
  EXPECT_EQ(node.stats().refused_ahead, 1u);
  ASSERT_TRUE(node.poll(0.01).latched);  // sample 0, at the gather's end (robot 1 silent)
  node.on_odometry(0.1, s.robots[2].initial_pose, 0.1);
  ASSERT_TRUE(node.poll(0.1).broadcast);  // sample 1
  // T0 = 0.1 s later robot 2 is at most 22 mm away (66 mm with its estimates' slack): 0.5 m is a forgery.
  node.on_broadcast(message_of(2, 1, 0.1, {p2.x + 0.5, p2.y, p2.theta}), 0.1);
  EXPECT_EQ(node.stats().refused_jump, 1u);
  node.on_broadcast(message_of(2, 1, 0.1, {p2.x + 0.02, p2.y, p2.theta}), 0.1);
  EXPECT_EQ(node.stats().received, 2u);
  EXPECT_EQ(node.stats().ignored, 0u);  // counted apart from the other refusals
}

}  // namespace
}  // namespace cotrack

namespace cotrack {
namespace {

// Lockstep across machines (docs/runtime.md, "--sim-time"): a node answered the clock that
// nothing is due to it before t_0, so the simulator may run the clock to t_0 without it, and
// its in-neighbours elsewhere broadcast sample 0 there. Their broadcasts can reach it before
// its own clock messages do: across network namespaces robot 3 still read t_0 − 0.6 s when
// robots 1's and 2's came. Judged against that stale reading they were refused as ahead, and
// its first latch missed both. Judged against the clock its answer let the fleet reach, they
// are held and latched at t_0, with nothing missing; an index beyond that is still refused.
TEST(NodeCore, UnderLockstepABroadcastOfASampleTheClockMayHaveReachedIsLatchedNotRefused) {
  const Scenario s = paper(1.0);
  const Pose p1 = shift_by_offset(s.robots[0].initial_pose, s.robots[0].offset);
  const Pose p2 = shift_by_offset(s.robots[1].initial_pose, s.robots[1].offset);
  auto at_start = [&](NodeCore& node) {
    node.on_odometry(-0.6, s.robots[2].initial_pose, -0.6);
    EXPECT_FALSE(node.poll(-0.6).broadcast);
    EXPECT_EQ(node.next_wakeup_s(), 0.0);  // what its answer to the clock says: until t_0
  };
  NodeCore unaware(s, 3), aware(s, 3);  // robot 3 hears robots 1 and 2
  at_start(unaware);
  at_start(aware);
  aware.clock_may_reach(0.0);
  for (NodeCore* n : {&unaware, &aware}) {
    n->on_broadcast(message_of(1, 0, 0.0, p1), -0.6);
    n->on_broadcast(message_of(2, 0, 0.0, p2), -0.6);
  }
  EXPECT_EQ(unaware.stats().refused_ahead, 2u);  // what the netns fleet did
  EXPECT_EQ(aware.stats().refused_ahead, 0u);
  aware.on_broadcast(message_of(2, 2, 0.08, p2), -0.6);  // 0.08 s > t_0 + T0: no peer is there
  EXPECT_EQ(aware.stats().refused_ahead, 1u);

  aware.on_odometry(0.0, s.robots[2].initial_pose, 0.0);
  const NodeStep first = aware.poll(0.0);
  EXPECT_TRUE(first.broadcast);
  EXPECT_TRUE(first.latched);  // both in already: no gather
  EXPECT_EQ(aware.stats().gathered_all, 1u);
  EXPECT_EQ(aware.stats().missed, 0u);
  unaware.on_odometry(0.0, s.robots[2].initial_pose, 0.0);
  EXPECT_FALSE(unaware.poll(0.0).latched);  // gathers for messages it has refused
  EXPECT_EQ(unaware.awaiting_from_network(), 2);
}

}  // namespace
}  // namespace cotrack
