// The fleet engine against the core's path, an independent long-double solution, and
// itself on other thread counts.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "cotrack/graph/generators.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "sim/reference_solution.hpp"
#include "support/paper_scenario.hpp"
#include "support/random_fleet.hpp"

namespace cotrack {
namespace {

using testing::paper_scenario;
using testing::random_fleet;

double pose_distance(const Pose& a, const Pose& b) {
  return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.theta - b.theta)});
}

/// World poses (leader first) of the engine at every sample up to t_end.
std::vector<std::vector<Pose>> engine_path(const Scenario& s, FleetEngineOptions o = {}) {
  std::vector<std::vector<Pose>> path;
  FleetEngine engine = FleetEngine::from_scenario(s, o);
  engine.run([&](const FleetEngine& e, std::size_t) {
    std::vector<Pose> p(static_cast<std::size_t>(e.num_robots()) + 1);
    for (int i = 0; i <= e.num_robots(); ++i) p[static_cast<std::size_t>(i)] = e.world_pose(i);
    path.push_back(std::move(p));
  });
  return path;
}

std::vector<std::vector<Pose>> core_path(const Scenario& s) {
  std::vector<std::vector<Pose>> path;
  simulate(s, [&](const Sample& x) { path.emplace_back(x.poses.begin(), x.poses.end()); });
  return path;
}

double max_path_difference(const std::vector<std::vector<Pose>>& a, const std::vector<std::vector<Pose>>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    for (std::size_t i = 0; i < a[k].size(); ++i) worst = std::max(worst, pose_distance(a[k][i], b[k][i]));
  return worst;
}


TEST(Quadrature, GaussLegendreIntegratesPolynomialsOfDegreeUpTo2mMinus1Exactly) {
  for (int m = 1; m <= 12; ++m) {
    const QuadratureRule r = QuadratureRule::gauss_legendre(m);
    for (int d = 0; d <= 2 * m - 1; ++d) {
      double sum = 0;
      for (int n = 0; n < m; ++n) sum += r.weights[n] * std::pow(r.nodes[n], d);
      EXPECT_NEAR(sum, 1.0 / (d + 1), 1e-15) << "m=" << m << " degree " << d;
    }
    EXPECT_TRUE(std::is_sorted(r.nodes.begin(), r.nodes.end()));
  }
}

TEST(Quadrature, GaussLobattoIntegratesPolynomialsOfDegreeUpTo2nMinus3ExactlyAndNoHigher) {
  for (int n = 2; n <= 12; ++n) {
    const QuadratureRule r = QuadratureRule::gauss_lobatto(n);
    ASSERT_EQ(r.nodes.size(), static_cast<std::size_t>(n));
    EXPECT_EQ(r.nodes.front(), 0.0);
    EXPECT_EQ(r.nodes.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(r.nodes.begin(), r.nodes.end()));
    for (int j = 0; j < n; ++j) EXPECT_NEAR(r.nodes[j] + r.nodes[n - 1 - j], 1.0, 1e-16) << n;
    auto integral = [&](int d) {
      double sum = 0;
      for (int j = 0; j < n; ++j) sum += r.weights[j] * std::pow(r.nodes[j], d);
      return sum;
    };
    for (int d = 0; d <= 2 * n - 3; ++d) EXPECT_NEAR(integral(d), 1.0 / (d + 1), 1e-15) << "n=" << n << " degree " << d;
    if (n <= 7) {  // degree 2n − 2 is not exact (the defect shrinks fast with n: 4e-10 at n = 9)
      EXPECT_GT(std::abs(integral(2 * n - 2) - 1.0 / (2 * n - 1)), 1e-12) << n;
    }
  }
  // n = 5 in closed form: 0, (1 ∓ √(3/7))/2, 1/2; weights 1/20, 49/180, 16/45.
  const QuadratureRule r = QuadratureRule::gauss_lobatto(5);
  EXPECT_NEAR(r.nodes[1], (1 - std::sqrt(3.0 / 7)) / 2, 1e-16);
  EXPECT_NEAR(r.nodes[2], 0.5, 1e-16);
  EXPECT_NEAR(r.weights[0], 1.0 / 20, 1e-16);
  EXPECT_NEAR(r.weights[1], 49.0 / 180, 1e-16);
  EXPECT_NEAR(r.weights[2], 16.0 / 45, 1e-16);
}

TEST(LeaderTrack, ChunksOfAnySizeGiveTheSameBits) {
  const Scenario s = paper_scenario(Law::sampled);
  const LeaderStepper stepper(s.leader, 0.04, 10.0, 5);  // 250 intervals
  std::vector<LeaderInterval> one(251), chunked(251);
  one[0] = chunked[0] = stepper.first();
  for (std::size_t k = 0; k < 250; ++k) stepper.advance(one[k], one[k + 1]);
  for (std::size_t k = 0, step = 1; k < 250; k += step, step = step % 97 + 13)
    stepper.advance(chunked[k], &chunked[k + 1], std::min<std::size_t>(step, 250 - k));
  for (std::size_t k = 0; k <= 250; ++k) {
    ASSERT_EQ(0, std::memcmp(&one[k].pose, &chunked[k].pose, sizeof(Pose))) << k;
    ASSERT_EQ(0, std::memcmp(&one[k].turn, &chunked[k].turn, sizeof one[k].turn)) << k;
    ASSERT_EQ(0, std::memcmp(&one[k].next_heading, &chunked[k].next_heading, sizeof(UnitComplex))) << k;
    ASSERT_EQ(one[k].broadcast.v0, chunked[k].broadcast.v0) << k;
  }
  EXPECT_EQ(one[250].broadcast.t, 10.0);
  EXPECT_THROW(stepper.advance(one[250], one[0]), std::invalid_argument);  // past the last sample
  // A shared track and a streamed leader: the same engine bits.
  const auto track = std::make_shared<LeaderTrack>(s.leader, 0.04, 100.0, 5);
  FleetEngine shared = FleetEngine::from_scenario(s, {}, track), streamed = FleetEngine::from_scenario(s);
  shared.run();
  streamed.run();
  for (int i = 0; i <= 4; ++i)
    EXPECT_EQ(0, std::memcmp(&shared.shifted_pose(i), &streamed.shifted_pose(i), sizeof(Pose))) << i;
}

TEST(FleetEngine, AgreesWithAnIndependentLongDoubleSolutionAtTwentySeconds) {
  for (Law law : {Law::sampled}) {
    Scenario s = paper_scenario(law);
    s.simulation.t_final_s = 20.0;
    const std::vector<Pose> ref = testing::reference_poses_at(s, 20.0L);
    for (int n : {3, 4, 5, 6, 7}) {
      const auto path = engine_path(s, {1, n});
      double worst = 0;
      for (std::size_t i = 0; i < ref.size(); ++i) worst = std::max(worst, pose_distance(path.back()[i], ref[i]));
      std::printf("n = %d Lobatto points: max pose error at t = 20 s vs long-double reference = %.3e\n", n, worst);
      if (n >= 5) {
        EXPECT_LT(worst, 1e-12) << n;
      }
    }
  }
}

TEST(FleetEngine, AgreesWithTheCorePathOnThePaperScenario) {
  for (Law law : {Law::sampled, Law::naive_hold}) {
    Scenario s = paper_scenario(law);
    s.simulation.t_final_s = 20.0;
    s.simulation.abs_tolerance = s.simulation.rel_tolerance = 1e-13;
    const double d = max_path_difference(engine_path(s), core_path(s));
    std::printf("%s: max difference over the path, engine vs core = %.3e\n", law_name(law), d);
    EXPECT_LT(d, 1e-11) << law_name(law);
  }
}

TEST(FleetEngine, AgreesWithTheCorePathOnAThousandRobotRandomGraph) {
  Scenario s = random_fleet(1000, 11, 1.0);
  s.simulation.abs_tolerance = s.simulation.rel_tolerance = 1e-13;
  const double d = max_path_difference(engine_path(s), core_path(s));
  std::printf("1000 robots: max difference over the path, engine vs core = %.3e\n", d);
  EXPECT_LT(d, 1e-11);
}

TEST(FleetEngine, OneTwoAndThreeThreadsGiveIdenticalBits) {
  const Scenario s = random_fleet(7000, 5, 0.6);  // ≥ 2048 robots per thread: 3 threads really run
  const auto one = engine_path(s, {1, 5});
  for (int threads : {2, 3}) {
    const auto many = engine_path(s, {threads, 5});
    ASSERT_EQ(one.size(), many.size());
    for (std::size_t k = 0; k < one.size(); ++k)
      ASSERT_EQ(0, std::memcmp(one[k].data(), many[k].data(), one[k].size() * sizeof(Pose))) << k;
  }
}

TEST(FleetEngine, BlocksWithLargeAnglesTakeTheScalarLoopWithTheSameBits) {
  // kω = 2: some robots turn by |Δω| h/2 > 1/4 at the start (their blocks take the scalar
  // loop with the library's sin/cos), most by less. 1 and 3 threads cut the blocks
  // differently, so a robot sits in a "large" block in one run and a "small" one in the other.
  Scenario s = random_fleet(7000, 9, 0.4);
  s.controller.gains.komega = 2.0;
  FleetEngine probe = FleetEngine::from_scenario(s);
  probe.run_until(0);
  int large = 0;
  for (int i = 1; i <= probe.num_robots(); ++i) large += std::abs(0.5 * 0.04 * probe.latched(i).domega) > 0.25;
  ASSERT_GT(large, 10);
  ASSERT_LT(large, 6900);
  FleetEngine whole = FleetEngine::from_scenario(s);
  whole.run();
  EXPECT_GT(whole.max_turn_per_interval(), 0.5);  // reported, for the user to see
  double first = 0;
  for (int i = 1; i <= probe.num_robots(); ++i) first = std::max(first, std::abs(0.04 * probe.latched(i).domega));
  EXPECT_GE(whole.max_turn_per_interval(), first);
  const auto one = engine_path(s, {1, 5});
  const auto three = engine_path(s, {3, 5});
  ASSERT_EQ(one.size(), three.size());
  for (std::size_t k = 0; k < one.size(); ++k)
    ASSERT_EQ(0, std::memcmp(one[k].data(), three[k].data(), one[k].size() * sizeof(Pose))) << k;
  // Against the core: the quadrature's error grows like (|Δω| h)^8 (degree 7). Here robots
  // turn by up to ~1.5 rad in one 0.04 s interval, and the error is ~1e-9; with h = 0.01
  // (turns 4× smaller) it is back at rounding level.
  for (double period : {0.04, 0.01}) {
    Scenario small = s;
    small.robots.resize(300);
    small.graph = random_graph(300, 3, 9).to_digraph();
    small.controller.period_s = small.simulation.output_period_s = period;
    small.simulation.abs_tolerance = small.simulation.rel_tolerance = 1e-13;
    const double d = max_path_difference(engine_path(small), core_path(small));
    std::printf("kω = 2, 300 robots, T0 = %g: max difference over the path, engine vs core = %.3e\n", period, d);
    EXPECT_LT(d, period > 0.02 ? 1e-8 : 1e-11) << period;
  }
}

TEST(FleetEngine, InputsAtSamplesAreTheCoresLawOnTheLocalView) {
  const Scenario s = paper_scenario(Law::sampled);
  FleetEngine engine = FleetEngine::from_scenario(s);
  engine.run_until(10);
  // Rebuild robot 3's LocalView by hand from what the engine's nodes broadcast, and call
  // the core's law: the same bits.
  std::vector<ReceivedBroadcast> nb;
  for (const InNeighbour& n : s.graph.in_neighbours(3)) nb.push_back({n.weight, engine.sent(n.j)});
  const LeaderBroadcast b = engine.leader().broadcast;
  const Velocity expected = sampled_law(consensus_feedback({engine.sent(3), nb, b, s.controller.gains}), b);
  EXPECT_EQ(engine.input(3).v, expected.v);
  EXPECT_EQ(engine.input(3).omega, expected.omega);
  EXPECT_EQ(engine.time(), 0.4);
  EXPECT_EQ(b.t, 0.4);
  // And what a node broadcasts is (θ, x̃) of its pose by (Tr-01): the engine's cos/sin come
  // from SLEEF (1 ulp) where the core's come from the C library, so to rounding.
  for (int i = 0; i <= engine.num_robots(); ++i) {
    const RobotBroadcast core = broadcast_of(engine.shifted_pose(i));
    EXPECT_EQ(engine.sent(i).theta, core.theta) << i;
    EXPECT_NEAR(engine.sent(i).x_tilde, core.x_tilde, 4e-16 * (1 + std::abs(core.x_tilde))) << i;
  }
}

TEST(FleetEngine, RunningInPiecesEqualsOneRun) {
  const Scenario s = random_fleet(50, 2, 1.0);
  FleetEngine a = FleetEngine::from_scenario(s), b = FleetEngine::from_scenario(s);
  a.run();
  b.run_until(7);
  b.run();
  for (int i = 0; i <= 50; ++i) EXPECT_EQ(0, std::memcmp(&a.shifted_pose(i), &b.shifted_pose(i), sizeof(Pose)));
}

TEST(FleetEngine, ReportsDivergence) {
  Scenario s = paper_scenario(Law::sampled);
  s.controller.gains.kv = 1e300;  // the feedback overflows
  s.robots[0].initial_pose.x = 1e10;
  FleetEngine engine = FleetEngine::from_scenario(s);
  engine.run();
  EXPECT_TRUE(engine.diverged());
  EXPECT_LT(engine.diverged_at(), 1.0);
}

TEST(FleetEngine, RejectsTheContinuousLaw) {
  EXPECT_THROW(FleetEngine::from_scenario(paper_scenario(Law::continuous)), std::invalid_argument);
}

}  // namespace
}  // namespace cotrack
