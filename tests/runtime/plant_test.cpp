// The plant's pure parts: a base holding each command until the next; option parsing.

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "cotrack/error.hpp"
#include "cotrack/model/arc.hpp"  // the exactness test below advances odometry as a node does
#include "cotrack/runtime/plant.hpp"

namespace cotrack::runtime {
namespace {

TEST(SimulatedBase, HoldsEachCommandUntilTheNext) {
  SimulatedBase base({1, 2, 0.5}, 1'000'000'000);
  EXPECT_EQ(base.pose_at(5'000'000'000).x, 1.0);  // at rest until commanded
  base.command({1.0, 0.5}, 2'000'000'000);
  base.command({0.5, -1.0}, 3'000'000'000);
  // The unicycle's arc in closed form, written out here (not the plant's advance_along_arc):
  // for (v, ω) held over dt from (x, y, θ), θ' = θ + ω dt, x' = x + (v/ω)(sin θ' − sin θ),
  // y' = y − (v/ω)(cos θ' − cos θ). At rest from 1 s to 2 s, (1, 0.5) from 2 s to 3 s (θ 0.5 → 1),
  // then (0.5, −1) for 0.25 s (θ 1 → 0.75).
  const double x1 = 1 + 2 * (std::sin(1.0) - std::sin(0.5)), y1 = 2 - 2 * (std::cos(1.0) - std::cos(0.5));
  const double x2 = x1 - 0.5 * (std::sin(0.75) - std::sin(1.0)), y2 = y1 + 0.5 * (std::cos(0.75) - std::cos(1.0));
  const Pose p = base.pose_at(3'250'000'000);
  // Rounding only: the plant may evaluate the arc in another (equivalent) form.
  EXPECT_NEAR(p.x, x2, 1e-14);
  EXPECT_NEAR(p.y, y2, 1e-14);
  EXPECT_NEAR(p.theta, 0.75, 1e-15);
  base.command({0, 0}, 2'500'000'000);  // a command stamped in the past applies from now on
  EXPECT_EQ(base.since_ns(), 3'000'000'000);
}

TEST(Plant, CmdVelTypes) {
  EXPECT_EQ(parse_cmd_vel_type("twist"), CmdVelType::twist);
  EXPECT_EQ(parse_cmd_vel_type("twist-stamped"), CmdVelType::twist_stamped);
  EXPECT_THROW(parse_cmd_vel_type("Twist"), InputError);
  EXPECT_STREQ(cmd_vel_type_name(CmdVelType::twist_stamped), "twist-stamped");
}

// The launch's odometry lead: min(half an odometry period, a quarter of a command period).
TEST(Plant, TheLaunchsOdometryLeadFallsBetweenTheBurstsAndStaysExact) {
  EXPECT_DOUBLE_EQ(odom_lead_between_bursts_s(100, 50), 0.005);   // the defaults: midway between t_k's
  EXPECT_DOUBLE_EQ(odom_lead_between_bursts_s(100, 100), 0.0025);  // a quarter of a 10 ms command period
  EXPECT_DOUBLE_EQ(odom_lead_between_bursts_s(50, 10), 0.01);
  // Defaults, T0 = 40 ms: every odometry instant t_k − lead + m/100 is 5 ms from every
  // sampling instant and every command instant (the 50 Hz grid), so the bursts never meet.
  const double lead = odom_lead_between_bursts_s(100, 50);
  for (int m = 0; m < 400; ++m) {
    const double odom = 4.0 - lead + m * 0.01;
    const double to_command_grid = std::abs(odom / 0.02 - std::round(odom / 0.02)) * 0.02;
    EXPECT_NEAR(to_command_grid, 0.005, 1e-9) << odom;
  }
  // Exactness: the node advances the odometry of t_k − lead along its last command, sent at
  // t_k − 1/command_rate. If that command reached the base within 1/command_rate − lead, the
  // advance is the base's own pose at t_k; a command that arrives later is not.
  const double period = 1.0 / 50;
  const Velocity before{0.4, -0.2}, last{1.0, 0.6};
  auto advanced_minus_true = [&](double latency_s) {
    SimulatedBase base({0, 0, 0.3}, 0);
    base.command(before, 0);
    const auto ns = [](double t) { return static_cast<std::int64_t>(std::llround(t * 1e9)); };
    const double t_k = 1.0 + period, arrival = 1.0 + latency_s;  // sent at 1.0 = t_k − period
    // The base is driven forward in time: the command, and the odometry, in the order they happen.
    std::optional<Pose> odom;
    if (arrival > t_k - lead) odom = base.pose_at(ns(t_k - lead));
    base.command(last, ns(arrival));
    if (!odom) odom = base.pose_at(ns(t_k - lead));
    const Pose truth = base.pose_at(ns(t_k));
    const Pose adv = advance_along_arc(*odom, last, lead);
    return std::hypot(adv.x - truth.x, adv.y - truth.y);
  };
  EXPECT_LT(advanced_minus_true(0.75 * period - 1e-4), 1e-12);  // within the latency budget: exact
  EXPECT_GT(advanced_minus_true(0.75 * period + 1e-3), 1e-5);   // beyond it: not
}

}  // namespace
}  // namespace cotrack::runtime
