// The per-robot laws: formulas by hand and the distributed contract.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "cotrack/control/laws.hpp"
#include "cotrack/control/robot_controller.hpp"
#include "cotrack/graph/digraph.hpp"

namespace cotrack {
namespace {

TEST(Laws, VirtualErrorsByHand) {
  // Robot at (1, 0, 0) hears the leader at the origin (a = 2) and a robot at (0, 1, π/2) (a = 0.5).
  const ReceivedBroadcast nb[] = {{2.0, broadcast_of({0, 0, 0})}, {0.5, broadcast_of({0, 1, M_PI / 2})}};
  const LocalView v{broadcast_of({1, 0, 0}), nb, {0.0, 4.0, 0.8}, {1.5, 0.25}};
  // x̃ of self = 1; leader x̃ = 0; neighbour x̃ = cos(π/2)·0 + sin(π/2)·1 = 1.
  EXPECT_EQ(v.self.x_tilde, 1.0);
  EXPECT_EQ(nb[0].from.x_tilde, 0.0);
  EXPECT_NEAR(nb[1].from.x_tilde, 1.0, 1e-16);
  EXPECT_EQ(nb[1].from.theta, M_PI / 2);
  const VirtualErrors e = virtual_errors(v);
  EXPECT_NEAR(e.e_x_tilde, 2.0 * (1 - 0) + 0.5 * (1 - 1), 1e-15);
  EXPECT_NEAR(e.e_theta, 2.0 * 0 + 0.5 * (0 - M_PI / 2), 1e-15);
  const Velocity u = continuous_law(v);
  EXPECT_NEAR(u.v, -1.5 * 2.0 + 4.0, 1e-15);
  EXPECT_NEAR(u.omega, -0.25 * (-0.25 * M_PI) + 0.8, 1e-15);
}

TEST(Laws, SampledAndNaiveHoldDifferOnlyInTheLeaderTerm) {
  const ConsensusFeedback f{-0.3, 0.1};
  const Velocity s = sampled_law(f, {1.0, 4.2, 0.7});
  const Velocity h = naive_hold_law(f, {0.96, 4.1, 0.75});
  EXPECT_DOUBLE_EQ(s.v, 3.9);
  EXPECT_DOUBLE_EQ(s.omega, 0.8);
  EXPECT_DOUBLE_EQ(h.v, 3.8);
  EXPECT_DOUBLE_EQ(h.omega, 0.85);
}

TEST(Distributed, PerturbingANonNeighbourLeavesTheCommandBitIdentical) {
  // Paper graph: robot 2 hears only robot 1. Robots 3 and 4 are not its in-neighbours.
  const Digraph g(4, {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 1, 1.0}, {1, 3, 1.0}});
  RobotControllerOptions o;
  o.law = Law::sampled;
  o.gains = {1.0, 0.5};
  // Robot 2's controller, as it runs on the robot: every node's broadcast of sample k reaches
  // it (a broadcast medium), it keeps what its in-neighbours sent and latches.
  RobotController robot2(2, g.in_neighbours(2), o);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5, 5);
  std::vector<Pose> poses(5);  // offset-shifted, 0 = leader
  for (Pose& p : poses) p = {u(rng), u(rng), u(rng)};
  std::int64_t k = 0;
  auto command = [&] {
    const LeaderBroadcast b{0.04 * static_cast<double>(k), 4.1, 0.7};
    for (int j : {0, 1, 3, 4}) {
      const Receipt r = robot2.receive(message_of(j, k, b.t, poses[static_cast<std::size_t>(j)]));
      EXPECT_EQ(r, j == 1 ? Receipt::accepted : Receipt::not_in_neighbour) << "from node " << j;
    }
    robot2.broadcast_at(k, b.t, poses[2]);
    robot2.latch(b);
    ++k;
    return robot2.command(b);
  };
  const Velocity before = command();
  for (int other : {3, 4}) {
    poses[static_cast<std::size_t>(other)].x += 1.234;
    poses[static_cast<std::size_t>(other)].theta -= 0.5;
  }
  const Velocity after = command();
  EXPECT_EQ(std::memcmp(&before, &after, sizeof before), 0);
  // The leader is not robot 2's in-neighbour either: moving it changes nothing.
  poses[0].y += 3.0;
  const Velocity after_leader = command();
  EXPECT_EQ(std::memcmp(&before, &after_leader, sizeof before), 0);
  // ... while perturbing its in-neighbour 1 does change it (the test can fail).
  poses[1].theta += 1e-9;
  const Velocity after_neighbour = command();
  EXPECT_NE(before.omega, after_neighbour.omega);
}

}  // namespace
}  // namespace cotrack
