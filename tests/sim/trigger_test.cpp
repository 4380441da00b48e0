// Event-triggered broadcasting (control/trigger.hpp) on the general simulator: zero thresholds
// are the periodic run bit for bit, messages are counted, a huge threshold sends one message.

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/leader_path.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack {
namespace {

struct Recorded {
  std::vector<Pose> poses;  // every output, every node, in order
  std::vector<Velocity> inputs;
  SimulationReport report;
};

Recorded run(const Scenario& s) {
  Recorded r;
  r.report = simulate(s, [&](const Sample& x) {
    r.poses.insert(r.poses.end(), x.poses.begin(), x.poses.end());
    r.inputs.insert(r.inputs.end(), x.inputs.begin(), x.inputs.end());
  });
  return r;
}

Scenario triggered(Law law, double c0, double c1, double alpha, TriggerPredictor p, double t_final = 20.0) {
  Scenario s = testing::paper_scenario(law);
  s.simulation.t_final_s = t_final;
  s.controller.trigger = {TriggerRule::threshold, c0, c1, alpha, p};
  return s;
}

bool same_bits(const Recorded& a, const Recorded& b) {
  return a.poses.size() == b.poses.size() && a.inputs.size() == b.inputs.size() &&
         std::memcmp(a.poses.data(), b.poses.data(), a.poses.size() * sizeof(Pose)) == 0 &&
         std::memcmp(a.inputs.data(), b.inputs.data(), a.inputs.size() * sizeof(Velocity)) == 0;
}

TEST(Trigger, ZeroThresholdsAreThePeriodicRunBitForBit) {
  for (Law law : {Law::sampled, Law::naive_hold}) {
    Scenario periodic = testing::paper_scenario(law);
    periodic.simulation.t_final_s = 20.0;
    const Recorded p = run(periodic);
    for (TriggerPredictor pr : {TriggerPredictor::hold, TriggerPredictor::leader}) {
      const Recorded t = run(triggered(law, 0.0, 0.0, 0.0, pr));
      EXPECT_TRUE(same_bits(p, t)) << law_name(law) << " predictor " << static_cast<int>(pr);
      EXPECT_EQ(t.report.total.sent, p.report.total.sent);
    }
  }
}

TEST(Trigger, MessagesAreCountedPerBroadcastAndReceiver) {
  const Recorded t = run(triggered(Law::sampled, 0.01, 0.0, 0.0, TriggerPredictor::leader));
  // The paper's graph: out-degrees 2, 1, 1, 1 of robots 1..4 (1→2, 1→3; 2→3; 3→4; 4→1).
  const std::uint64_t out_degree[] = {1, 2, 1, 1, 1};
  std::uint64_t suppressed = 0;
  for (std::size_t i = 1; i <= 4; ++i) {
    const NodeTraffic& n = t.report.nodes[i];
    EXPECT_EQ(n.broadcasts + n.suppressed, n.samples) << i;
    EXPECT_EQ(n.sent, out_degree[i] * n.broadcasts) << i;
    EXPECT_GE(n.broadcasts, 1u) << i;
    suppressed += n.suppressed;
  }
  EXPECT_GT(suppressed, 0u);  // the threshold kept some samples silent
  // The leader is periodic: 501 samples (t_k = 0.04 k ≤ 20) to robot 1.
  EXPECT_EQ(t.report.nodes[0].sent, 501u);
}

TEST(Trigger, AHugeThresholdSendsOnlyTheFirstMessage) {
  for (TriggerPredictor pr : {TriggerPredictor::hold, TriggerPredictor::leader}) {
    const Recorded t = run(triggered(Law::sampled, 1e9, 0.0, 0.0, pr));
    const std::uint64_t out_degree[] = {1, 2, 1, 1, 1};
    for (std::size_t i = 1; i <= 4; ++i) {
      EXPECT_EQ(t.report.nodes[i].broadcasts, 1u) << i;
      EXPECT_EQ(t.report.nodes[i].sent, out_degree[i]) << i;
      EXPECT_EQ(t.report.nodes[i].suppressed, 500u) << i;
    }
  }
}

TEST(Trigger, TheLeaderPredictorSendsFewerMessagesThanHoldOnTheMove) {
  // A formation on the move changes θ and x̃ at every sample: hold crosses a small threshold
  // nearly always; the leader predictor explains the motion and sends far less.
  // Over the paper's 100 s (in the first 20 s the transient makes both send often).
  const Recorded hold = run(triggered(Law::sampled, 0.01, 0.0, 0.0, TriggerPredictor::hold, 100.0));
  const Recorded leader = run(triggered(Law::sampled, 0.01, 0.0, 0.0, TriggerPredictor::leader, 100.0));
  EXPECT_GT(hold.report.total.broadcasts, 0.99 * 4 * 2501);
  EXPECT_LT(leader.report.total.broadcasts, 0.5 * hold.report.total.broadcasts);
}

TEST(Trigger, ADecayingThresholdStillConverges) {
  // c0 = 0: the threshold c1 e^{−αt} vanishes, so the loop ends as the periodic one does.
  Scenario s = triggered(Law::sampled, 0.0, 0.1, 0.2, TriggerPredictor::leader, 100.0);
  double last = 0;
  const SimulationReport r = simulate(s, [&](const Sample& x) {
    last = 0;
    for (std::size_t i = 1; i < x.shifted_poses.size(); ++i)
      last = std::max(last, std::hypot(x.shifted_poses[i].x - x.shifted_poses[0].x,
                                       x.shifted_poses[i].y - x.shifted_poses[0].y));
  });
  EXPECT_LT(last, 1e-3);
  EXPECT_GT(r.total.suppressed, 0u);
}

TEST(Trigger, TheClosedFormLeaderMotionIsTheIntegratedOne) {
  // (T3) from the leader's poses at the two instants against the error-controlled integration
  // of (mb-01) under (v0, ω0) from the same pose (the delay compensation's advance).
  const Scenario s = testing::paper_scenario(Law::sampled);
  const std::vector<Pose> path = leader_path(s.leader, 10.0, {.step_s = 0.5});
  const Pose start{0.7, -1.2, 2.5};
  double worst = 0;
  for (std::size_t a : {0u, 3u, 7u})
    for (std::size_t b : {a + 1, a + 4, std::size_t{20}}) {
      const Pose exact = advance_along_leader(s.leader, start, 0.5 * a, 0.5 * b);
      const Pose closed = advance_with_leader_poses(start, path[a], path[b]);
      worst = std::max({worst, std::abs(exact.x - closed.x), std::abs(exact.y - closed.y),
                        std::abs(exact.theta - closed.theta)});
    }
  std::printf("closed form vs integrated, spans 0.5..10 s: max difference %.3e\n", worst);
  EXPECT_LT(worst, 1e-9);
  // Not the identity: the pose does move (≈ 4 m/s · 0.5 s at least).
  const Pose moved = advance_with_leader_poses(start, path[0], path[1]);
  EXPECT_GT(std::hypot(moved.x - start.x, moved.y - start.y), 1.5);
}

}  // namespace
}  // namespace cotrack
