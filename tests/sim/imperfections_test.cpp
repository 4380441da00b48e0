// The simulator with imperfect networks, checked against closed forms and independent
// references, never against itself (issue: the network between robots as it really is).
#include <gtest/gtest.h>

#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <vector>

#include "cotrack/sim/channel.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/leader_path.hpp"
#include "support/engine_runs.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack {
namespace {

using testing::max_deviation;
using testing::paper_scenario;

Scenario short_paper(double t_final = 10.0, Law law = Law::sampled) {
  Scenario s = paper_scenario(law);
  s.simulation.t_final_s = t_final;
  return s;
}

/// Every output's time, poses and inputs, as bits.
std::uint64_t digest(const Scenario& s) {
  std::uint64_t h = 1469598103934665603ULL;
  auto add = [&](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    for (int i = 0; i < 8; ++i) h = (h ^ ((b >> (8 * i)) & 0xFF)) * 1099511628211ULL;
  };
  simulate(s, [&](const Sample& x) {
    add(x.t);
    for (const Pose& p : x.poses) add(p.x), add(p.y), add(p.theta);
    for (const Velocity& u : x.inputs) add(u.v), add(u.omega);
  });
  return h;
}

std::vector<Pose> final_poses(const Scenario& s) {
  std::vector<Pose> last;
  simulate(s, [&](const Sample& x) { last.assign(x.poses.begin(), x.poses.end()); });
  return last;
}


void expect_same_bits(const std::vector<Pose>& a, const std::vector<Pose>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x) << "node " << i;
    EXPECT_EQ(a[i].y, b[i].y) << "node " << i;
    EXPECT_EQ(a[i].theta, b[i].theta) << "node " << i;
  }
}

// Digests of the paper scenario's outputs (t_final 100 s, every output's t, poses and inputs)
// as the simulator gave them before the controller object and the channel existed (checked
// then against the CSV outputs of the earlier binary, which round-trip every double exactly).
constexpr std::uint64_t kPaperSampledDigest = 3661585359130083187ULL;
constexpr std::uint64_t kPaperNaiveHoldDigest = 8524614900569306531ULL;
constexpr std::uint64_t kPaperContinuousDigest = 3795431759291544893ULL;

TEST(IdealNetwork, PaperOutputsAreTheStoredDigests) {
  EXPECT_EQ(digest(paper_scenario(Law::sampled)), kPaperSampledDigest);
  EXPECT_EQ(digest(paper_scenario(Law::naive_hold)), kPaperNaiveHoldDigest);
  EXPECT_EQ(digest(paper_scenario(Law::continuous)), kPaperContinuousDigest);
}

TEST(IdealNetwork, ZeroLossAndOneModeScheduleChangeNoBit) {
  const Scenario s = short_paper();
  const std::vector<Pose> ideal = final_poses(s);
  Scenario zero_loss = s;
  zero_loss.imperfections.network.loss_model = LossModel::bernoulli;
  zero_loss.imperfections.network.loss_probability = 0.0;
  expect_same_bits(final_poses(zero_loss), ideal);
  Scenario one_mode = s;
  one_mode.imperfections.schedule.modes = {{0.0, s.graph.edges()}};
  expect_same_bits(final_poses(one_mode), ideal);
}

TEST(LossyNetwork, LosingEveryMessageOfOneEdgeIsTheScenarioWithoutThatEdge) {
  // Robot 3 hears 1 and 2; losing every message 1 → 3 leaves 1 out of its sums for good.
  Scenario lossy = short_paper();
  lossy.imperfections.network.edge_loss = {{1, 3, 1.0}};
  Scenario without = short_paper();
  std::vector<Edge> edges;
  for (const Edge& e : without.graph.edges())
    if (!(e.from == 1 && e.to == 3)) edges.push_back(e);
  without.graph = Digraph(4, edges);
  expect_same_bits(final_poses(lossy), final_poses(without));
}

TEST(LossyNetwork, LosingEveryMessageIsOpenLoopOnTheLeadersVelocities) {
  Scenario s = short_paper(5.0);
  s.imperfections.network.loss_model = LossModel::bernoulli;
  s.imperfections.network.loss_probability = 1.0;
  const std::vector<Pose> run = final_poses(s);
  // Nobody hears anybody: every robot's feedback is an empty sum, so it drives (v0, ω0).
  for (int i = 1; i <= 4; ++i) {
    const Pose p0 = s.robots[static_cast<std::size_t>(i - 1)].initial_pose;
    const Pose p = advance_along_leader(s.leader, p0, 0.0, 5.0);
    EXPECT_NEAR(run[static_cast<std::size_t>(i)].x, p.x, 1e-8) << i;
    EXPECT_NEAR(run[static_cast<std::size_t>(i)].y, p.y, 1e-8) << i;
    EXPECT_NEAR(run[static_cast<std::size_t>(i)].theta, p.theta, 1e-10) << i;
  }
}

TEST(LossyNetwork, LossCountsMatchTheProbabilityWithinFourStandardErrors) {
  for (double p : {0.1, 0.3, 0.6}) {
    Scenario s = short_paper(20.0);
    s.seed = 11;
    s.imperfections.network.loss_model = LossModel::bernoulli;
    s.imperfections.network.loss_probability = p;
    const SimulationReport r = simulate(s, [](const Sample&) {});
    ASSERT_GT(r.total.sent, 1000u);
    EXPECT_EQ(r.total.sent, r.total.delivered + r.total.lost);
    const double n = static_cast<double>(r.total.sent);
    const double rate = static_cast<double>(r.total.lost) / n;
    EXPECT_LT(std::abs(rate - p), 4 * std::sqrt(p * (1 - p) / n)) << "p = " << p << ", rate " << rate;
  }
}

TEST(LossyNetwork, GilbertElliottLossRateIsTheChainsStationaryRate) {
  NetworkSpec spec;
  spec.loss_model = LossModel::gilbert_elliott;
  spec.gilbert_elliott = {0.05, 0.25, 0.01, 0.9};
  Channel channel(spec, 5);
  std::size_t lost = 0, bursts = 0;
  bool was_lost = false;
  const std::int64_t n = 200000;
  for (std::int64_t k = 0; k < n; ++k) {
    const bool l = !channel.transmit(1, 2, k, 0.04 * static_cast<double>(k)).delivered;
    lost += l;
    bursts += l && !was_lost;
    was_lost = l;
  }
  const GilbertElliott& g = spec.gilbert_elliott;
  const double stationary = (g.p_bg * g.loss_good + g.p_gb * g.loss_bad) / (g.p_gb + g.p_bg);
  // Messages are correlated through the chain: allow 4 standard errors of a sample whose
  // effective size is n / (mean burst length of the bad state, 1/p_bg = 4).
  const double se = std::sqrt(stationary * (1 - stationary) / (static_cast<double>(n) / 4));
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(n), stationary, 4 * se);
  EXPECT_GT(bursts, 0u);
}

TEST(NoisySensing, NoiseToZeroConvergesToTheNoiselessRun) {
  const Scenario s = short_paper();
  const std::vector<Pose> clean = final_poses(s);
  double previous = HUGE_VAL;
  for (double sigma : {1e-2, 1e-4, 1e-6}) {
    Scenario noisy = s;
    noisy.seed = 3;
    noisy.imperfections.noise = {sigma, sigma, sigma};
    const double d = max_deviation(final_poses(noisy), clean);
    EXPECT_GT(d, 0.0);
    EXPECT_LT(d, 100 * sigma) << sigma;  // linear in σ: a stable loop filters the noise
    EXPECT_LT(d, previous / 10) << sigma;
    previous = d;
  }
}

/// The sampled loop with a constant delay, written independently: node poses are stored at
/// every t_k; at t_k robot i uses its own pose at t_k and each in-neighbour's pose at the
/// newest t_m with t_m + d ≤ t_k + 1 ns (none yet: left out), sums the virtual errors itself, and
/// every interval is integrated by Odeint's Runge–Kutta–Fehlberg 7(8).
std::vector<Pose> delayed_reference(const Scenario& s, double delay) {
  namespace odeint = boost::numeric::odeint;
  const int n = s.num_robots();
  const double T0 = s.controller.period_s;
  const auto K = static_cast<std::int64_t>(std::llround(s.simulation.t_final_s / T0));
  using State = std::vector<double>;
  State x(static_cast<std::size_t>(3 * (n + 1)));
  auto shifted = [&](const State& st, int node) {
    Pose p{st[static_cast<std::size_t>(3 * node)], st[static_cast<std::size_t>(3 * node + 1)],
           st[static_cast<std::size_t>(3 * node + 2)]};
    if (node > 0) p = shift_by_offset(p, s.robots[static_cast<std::size_t>(node - 1)].offset);
    return p;
  };
  const Pose l0 = s.leader.initial_pose();
  x[0] = l0.x, x[1] = l0.y, x[2] = l0.theta;
  for (int i = 1; i <= n; ++i) {
    const Pose p = s.robots[static_cast<std::size_t>(i - 1)].initial_pose;
    x[static_cast<std::size_t>(3 * i)] = p.x, x[static_cast<std::size_t>(3 * i + 1)] = p.y,
                                    x[static_cast<std::size_t>(3 * i + 2)] = p.theta;
  }
  std::vector<std::vector<Pose>> history;  // history[k][node], shifted
  std::vector<double> dv(static_cast<std::size_t>(n + 1)), dw(static_cast<std::size_t>(n + 1));
  for (std::int64_t k = 0; k < K; ++k) {
    const double tk = static_cast<double>(k) * T0;
    std::vector<Pose> now;
    for (int node = 0; node <= n; ++node) now.push_back(shifted(x, node));
    history.push_back(now);
    for (int i = 1; i <= n; ++i) {
      const Pose self = now[static_cast<std::size_t>(i)];
      double et = 0, ex = 0;
      for (const InNeighbour& nb : s.graph.in_neighbours(i)) {
        std::int64_t m = k;
        while (m >= 0 && !(static_cast<double>(m) * T0 + delay <= tk + 1e-9)) --m;  // 1 ns: kArrivalTolerance_s
        if (m < 0) continue;
        const Pose pj = history[static_cast<std::size_t>(m)][static_cast<std::size_t>(nb.j)];
        et += nb.weight * (self.theta - pj.theta);
        ex += nb.weight * ((std::cos(self.theta) * self.x + std::sin(self.theta) * self.y) -
                           (std::cos(pj.theta) * pj.x + std::sin(pj.theta) * pj.y));
      }
      dv[static_cast<std::size_t>(i)] = -s.controller.gains.kv * ex;
      dw[static_cast<std::size_t>(i)] = -s.controller.gains.komega * et;
    }
    auto rhs = [&](const State& st, State& d, double t) {
      for (int node = 0; node <= n; ++node) {
        const auto u = static_cast<std::size_t>(node);
        const double v = s.leader.v0(t) + dv[u] * (node > 0), w = s.leader.omega0(t) + dw[u] * (node > 0);
        d[3 * u] = v * std::cos(st[3 * u + 2]);
        d[3 * u + 1] = v * std::sin(st[3 * u + 2]);
        d[3 * u + 2] = w;
      }
    };
    odeint::integrate_adaptive(odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_fehlberg78<State>()), rhs,
                               x, tk, static_cast<double>(k + 1) * T0, T0 / 4);
  }
  std::vector<Pose> out;
  for (int node = 0; node <= n; ++node)
    out.push_back({x[static_cast<std::size_t>(3 * node)], x[static_cast<std::size_t>(3 * node + 1)],
                   x[static_cast<std::size_t>(3 * node + 2)]});
  return out;
}

TEST(DelayedNetwork, ConstantDelayEqualsTheIndependentHistoryReference) {
  for (double delay : {0.02, 0.04, 0.1}) {  // less than, one, and 2.5 sampling periods
    Scenario s = short_paper(4.0);
    s.imperfections.network.delay_s = {delay, delay};
    const std::vector<Pose> run = final_poses(s), ref = delayed_reference(s, delay);
    EXPECT_LT(max_deviation(run, ref), 1e-9) << "delay " << delay;
    const SimulationReport r = simulate(s, [](const Sample&) {});
    // Every latched message is ⌈d/T0⌉ samples old, but for the first samples (not heard yet).
    EXPECT_NEAR(r.total.max_age_s, std::ceil(delay / 0.04 - 1e-9) * 0.04, 1e-12) << delay;
  }
}

TEST(DelayedNetwork, CompensationRecoversMostOfWhatTheDelayCosts) {
  Scenario s = short_paper(40.0);
  s.imperfections.network.delay_s = {0.04, 0.04};
  auto final_error = [](const Scenario& sc) {
    double e = 0;
    simulate(sc, [&](const Sample& x) {
      e = 0;
      for (std::size_t i = 1; i < x.shifted_poses.size(); ++i)
        e = std::max(e, std::hypot(x.shifted_poses[i].x - x.shifted_poses[0].x, x.shifted_poses[i].y - x.shifted_poses[0].y));
    });
    return e;
  };
  const double plain = final_error(s);
  s.imperfections.network.compensation = Compensation::leader;
  const double compensated = final_error(s);
  EXPECT_GT(plain, 0.1);               // one sample old at 4 m/s: tens of centimetres
  EXPECT_LT(compensated, plain / 10);  // the leader's motion explains nearly all of it
}

TEST(AsynchronousClocks, IdealClocksAreTheSynchronousLoopAndOffsetsChangeIt) {
  const Scenario s = short_paper();
  Scenario ideal = s;
  ideal.imperfections.clocks.robots.assign(4, RobotClock{});
  expect_same_bits(final_poses(ideal), final_poses(s));
  Scenario async = s;
  async.imperfections.clocks.robots = {{0.01, 0, 0}, {0.02, 0, 0}, {0.005, 50, 0}, {0.03, 0, 1e-4}};
  const SimulationReport r = simulate(async, [](const Sample&) {});
  EXPECT_EQ(r.nodes[1].samples, 250u);  // t_k = 0.01 + 0.04 k < 10 for k = 0..249
  EXPECT_GT(max_deviation(final_poses(async), final_poses(s)), 0.0);
}

TEST(SwitchingGraph, IntervalsWithoutASpanningTreeAreReported) {
  Scenario s = short_paper();
  // From 2 s to 5 s robot 1 no longer hears the leader: nobody does.
  std::vector<Edge> cut;
  for (const Edge& e : s.graph.edges())
    if (e.from != 0) cut.push_back(e);
  s.imperfections.schedule.modes = {{0.0, s.graph.edges()}, {2.0, cut}, {5.0, s.graph.edges()}};
  const SimulationReport r = simulate(s, [](const Sample&) {});
  ASSERT_EQ(r.intervals_without_spanning_tree.size(), 1u);
  EXPECT_EQ(r.intervals_without_spanning_tree[0].first, 2.0);
  EXPECT_EQ(r.intervals_without_spanning_tree[0].second, 5.0);
  EXPECT_EQ(r.time_without_spanning_tree_s, 3.0);
}

TEST(Imperfections, TheContinuousLawRefusesThem) {
  Scenario s = short_paper(1.0, Law::continuous);
  s.imperfections.network.loss_model = LossModel::bernoulli;
  s.imperfections.network.loss_probability = 0.1;
  EXPECT_THROW(simulate(s, [](const Sample&) {}), std::invalid_argument);
}

}  // namespace
}  // namespace cotrack
