// The fleet engine with delay, loss and sensing noise, against the general simulator
// (closed_loop.cpp, the RobotController seam), against itself on other thread counts, and
// its refusals of what it cannot run exactly.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "cotrack/error.hpp"
#include "cotrack/graph/generators.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/channel.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "support/engine_runs.hpp"
#include "support/paper_scenario.hpp"
#include "support/random_fleet.hpp"

namespace cotrack {
namespace {

using testing::core_run;
using testing::CoreRun;
using testing::EngineRun;
using testing::engine_run;
using testing::max_deviation;
using testing::paper_scenario;

/// The random fleet at tolerances 1e-13, so that the general simulator is within rounding
/// of the fleet engine.
Scenario tight_random_fleet(int n, std::uint64_t seed, double t_final) {
  Scenario s = testing::random_fleet(n, seed, t_final);
  s.simulation.abs_tolerance = s.simulation.rel_tolerance = 1e-13;
  return s;
}


void lossy_noisy(Scenario& s, double delay_in_periods) {
  s.imperfections.network.loss_model = LossModel::bernoulli;
  s.imperfections.network.loss_probability = 0.3;
  const double d = delay_in_periods * s.controller.period_s;
  s.imperfections.network.delay_s = {d, d};
  s.imperfections.noise = {1e-3, 2e-3, 1e-3};
  s.seed = 42;
}

/// The engine against simulate(): every pose at t_final to 1e-10, and the same traffic.
void expect_agreement(const Scenario& s, const char* what) {
  const EngineRun e = engine_run(s);
  const CoreRun c = core_run(s);
  const double d = max_deviation(e.final, c.final);
  std::printf("%s: engine vs general simulator at t_final = %.3e\n", what, d);
  EXPECT_LT(d, 1e-10) << what;
  Scenario ideal = s;  // and the imperfection does change the run: the agreement is not the ideal loop's
  ideal.imperfections = {};
  EXPECT_GT(max_deviation(e.final, engine_run(ideal).final), 1e-6) << what;
  const NodeTraffic& t = c.report.total;
  EXPECT_EQ(e.traffic.sent, t.sent) << what;
  EXPECT_EQ(e.traffic.delivered, t.delivered) << what;
  EXPECT_EQ(e.traffic.lost, t.lost) << what;
  EXPECT_EQ(e.traffic.samples, t.samples) << what;
  EXPECT_EQ(e.traffic.latched, t.latched) << what;
  EXPECT_EQ(e.traffic.mean_age_s, t.mean_age_s) << what;  // the same ages, summed in robot order
  EXPECT_EQ(e.traffic.max_age_s, t.max_age_s) << what;
}

TEST(ChannelKeys, KeyedDrawsAreTheChannelsDrawsBitForBit) {
  for (std::uint64_t seed : {0ULL, 7ULL, 123456789ULL})
    for (std::int64_t k : {0LL, 1LL, 2LL, 999LL}) {
      const std::uint64_t a = edge_key(3, 17);
      const DrawKey key = draw_key(seed, DrawStream::loss, a, 0);
      EXPECT_EQ(channel_uniform(key, k), channel_uniform(seed, DrawStream::loss, a, 0, k));
      for (int w = 0; w < 3; ++w)
        EXPECT_EQ(channel_normal(key, k, w), channel_normal(seed, DrawStream::loss, a, 0, k, w));
      const SensingNoise noise{0.1, 0.2, 0.3};
      const Pose truth{1.0, -2.0, 0.5};
      const Pose a1 = measured_pose(noise, seed, 5, k, truth), a2 = measured_pose(noise, noise_key(seed, 5), k, truth);
      EXPECT_EQ(0, std::memcmp(&a1, &a2, sizeof(Pose)));
    }
  // The keyed transmit with its own chain equals the channel's, message after message.
  NetworkSpec spec;
  spec.loss_model = LossModel::gilbert_elliott;
  spec.gilbert_elliott = {0.1, 0.3, 0.05, 0.8};
  spec.delay_s = {0.01, 0.07};
  Channel channel(spec, 9);
  const EdgeDraws draws = channel.edge_draws(2, 5);
  GilbertElliottLink link;
  for (std::int64_t k = 0; k < 500; ++k) {
    const Transmission a = channel.transmit(2, 5, k, 0.04 * static_cast<double>(k));
    const Transmission b = channel.transmit(draws, k, 0.04 * static_cast<double>(k), link);
    ASSERT_EQ(a.delivered, b.delivered) << k;
    ASSERT_EQ(a.arrival_s, b.arrival_s) << k;
  }
}

TEST(FleetEngineNetwork, AgreesWithTheGeneralSimulatorUnderLossDelayAndNoise) {
  // 100 robots, random:3, 30 % Bernoulli loss, a constant delay of 0.5·T0, noise on x, y, θ.
  Scenario s = tight_random_fleet(100, 21, 2.0);
  lossy_noisy(s, 0.5);
  expect_agreement(s, "loss 0.3, delay 0.5 T0, noise");
}

TEST(FleetEngineNetwork, AgreesWithTheGeneralSimulatorUnderUniformDelayAndGilbertElliottLoss) {
  Scenario s = tight_random_fleet(100, 22, 2.0);
  lossy_noisy(s, 0.0);
  s.imperfections.network.loss_model = LossModel::gilbert_elliott;
  s.imperfections.network.gilbert_elliott = {0.1, 0.3, 0.05, 0.7};
  s.imperfections.network.delay_s = {0.0, 2.5 * s.controller.period_s};  // up to 3 samples late
  expect_agreement(s, "Gilbert-Elliott loss, uniform delay [0, 2.5 T0], noise");
}

TEST(FleetEngineNetwork, AgreesWithTheGeneralSimulatorUnderEachImperfectionAlone) {
  Scenario base = tight_random_fleet(60, 23, 1.6);  // t_final on the output grid: the core outputs it
  base.seed = 5;
  {
    Scenario s = base;
    s.imperfections.network.loss_model = LossModel::bernoulli;
    s.imperfections.network.loss_probability = 0.5;
    const int j = s.graph.in_neighbours(1)[0].j;
    s.imperfections.network.edge_loss = {{j, 1, 1.0}};  // robot 1 never hears j
    expect_agreement(s, "loss 0.5 with a per-edge override");
  }
  {
    Scenario s = base;
    s.imperfections.network.delay_s = {s.controller.period_s, s.controller.period_s};  // exactly one sample
    expect_agreement(s, "delay T0");
  }
  {
    Scenario s = base;
    s.imperfections.noise = {0.0, 0.0, 0.01};
    expect_agreement(s, "heading noise only");
  }
  {
    Scenario s = base;
    s.controller.law = Law::naive_hold;
    lossy_noisy(s, 1.5);
    expect_agreement(s, "naive hold, loss 0.3, delay 1.5 T0, noise");
  }
}

TEST(FleetEngineNetwork, OneAndFourThreadsGiveIdenticalBits) {
  // ≥ 2048 robots per thread, so four threads really split the fleet.
  Scenario s = tight_random_fleet(8400, 31, 0.6);
  lossy_noisy(s, 1.5);
  s.imperfections.network.loss_model = LossModel::gilbert_elliott;
  s.imperfections.network.gilbert_elliott = {0.2, 0.3, 0.1, 0.9};
  s.imperfections.network.delay_s = {0.0, 1.5 * s.controller.period_s};
  const EngineRun one = engine_run(s, 1), four = engine_run(s, 4);
  ASSERT_EQ(one.final.size(), four.final.size());
  EXPECT_EQ(0, std::memcmp(one.final.data(), four.final.data(), one.final.size() * sizeof(Pose)));
  EXPECT_EQ(one.traffic.sent, four.traffic.sent);
  EXPECT_EQ(one.traffic.lost, four.traffic.lost);
  EXPECT_EQ(one.traffic.latched, four.traffic.latched);
  EXPECT_EQ(one.traffic.mean_age_s, four.traffic.mean_age_s);
  EXPECT_EQ(one.traffic.max_age_s, four.traffic.max_age_s);
  EXPECT_GT(one.traffic.lost, 0u);
  EXPECT_GT(one.traffic.mean_age_s, 0.0);
}

TEST(FleetEngineNetwork, RunningInPiecesEqualsOneRun) {
  Scenario s = tight_random_fleet(50, 3, 1.0);
  lossy_noisy(s, 1.5);
  FleetEngine a = FleetEngine::from_scenario(s), b = FleetEngine::from_scenario(s);
  a.run();
  b.run_until(7);
  b.run_until(7);
  b.run();
  for (int i = 0; i <= 50; ++i) EXPECT_EQ(0, std::memcmp(&a.shifted_pose(i), &b.shifted_pose(i), sizeof(Pose)));
  EXPECT_EQ(a.traffic().sent, b.traffic().sent);
  EXPECT_EQ(a.traffic().mean_age_s, b.traffic().mean_age_s);
}

TEST(FleetEngineNetwork, NoImperfectionIsTheIdealEngineAndItsTraffic) {
  const Scenario s = tight_random_fleet(300, 4, 1.0);
  Scenario zero = s;  // loss 0 and delay 0 switched on: the channel runs, changes no bit
  zero.imperfections.network.loss_model = LossModel::bernoulli;
  zero.imperfections.network.loss_probability = 0.0;
  const EngineRun ideal = engine_run(s), with_channel = engine_run(zero);
  EXPECT_EQ(0, std::memcmp(ideal.final.data(), with_channel.final.data(), ideal.final.size() * sizeof(Pose)));
  EXPECT_EQ(ideal.traffic.sent, with_channel.traffic.sent);
  EXPECT_EQ(ideal.traffic.latched, with_channel.traffic.latched);
  EXPECT_EQ(with_channel.traffic.lost, 0u);
  const SimulationReport core = core_run(s).report;
  EXPECT_EQ(ideal.traffic.sent, core.total.sent);
  EXPECT_EQ(ideal.traffic.samples, core.total.samples);
  EXPECT_EQ(ideal.traffic.latched, core.total.latched);
}

TEST(FleetEngineNetwork, RefusesWhatItCannotRunExactlyNamingTheKey) {
  auto refused_key = [](const Scenario& s) {
    try {
      FleetEngine::from_scenario(s);
    } catch (const InputError& e) {
      EXPECT_EQ(e.where().file, s.source);
      return e.where().key;
    }
    return std::string("(accepted)");
  };
  Scenario s = paper_scenario(Law::sampled);
  s.imperfections.network.compensation = Compensation::leader;
  EXPECT_EQ(refused_key(s), "network.compensation");
  s = paper_scenario(Law::sampled);
  s.imperfections.clocks.robots = {{0.01, 0, 0}, {}, {}, {}};
  EXPECT_EQ(refused_key(s), "clocks");
  s = paper_scenario(Law::sampled);
  s.imperfections.schedule.modes = {{0.0, s.graph.edges()}};
  EXPECT_EQ(refused_key(s), "graph.schedule");
  s = paper_scenario(Law::sampled);
  s.imperfections.network.delay_s = {0.01, 0.02};
  s.imperfections.network.loss_model = LossModel::bernoulli;
  s.imperfections.noise.sigma_x = 0.1;
  EXPECT_EQ(refused_key(s), "(accepted)");
}

}  // namespace
}  // namespace cotrack
