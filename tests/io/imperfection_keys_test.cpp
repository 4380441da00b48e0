// The imperfection keys of scenario files (seed, network, sensing, clocks, graph.schedule):
// each parsed into Scenario::imperfections with its value, the defaults when absent, the
// clocks drawn from the seed by the documented stream, and every key reachable by --set
// and by `cotrack sweep --param`. Errors are in imperfection_errors_test.cpp.

#include <gtest/gtest.h>

#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "cotrack/graph/generators.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/study/sweep.hpp"
#include "io/scenario_test_support.hpp"
#include "support/source_files.hpp"

namespace cotrack {
namespace {

using test::dump;
using test::edit;
using test::kValid;
using test::load;

using cotrack::testing::kPaperYaml;


/// kValid's static graph replaced by a schedule of two modes (lines 9-16).
const std::string kModes = edit(kValid, "  edges:\n    - [0, 1]\n    - [1, 2, 2.0]\n",
                                "  schedule:\n"                              // 10
                                "    modes:\n"                               // 11
                                "      - from: 0\n"                          // 12
                                "        edges: [[0, 1], [1, 2, 2.0]]\n"     // 13
                                "      - from: 5\n"                          // 14
                                "        edges: [[0, 2], [2, 1], [1, 2, 3]]\n"  // 15
                                "    repeat: 8\n");                          // 16

// ---- defaults ----------------------------------------------------------------------------

TEST(ImperfectionKeys, AbsentKeysGiveTheIdealLoop) {
  const Scenario s = load(kValid);
  EXPECT_EQ(s.seed, 0u);
  EXPECT_TRUE(s.imperfections.ideal());
  EXPECT_EQ(dump(s.imperfections), dump(Imperfections{}));
  EXPECT_TRUE(s.imperfections.clocks.robots.empty());
  EXPECT_TRUE(s.imperfections.schedule.is_static());
}

TEST(ImperfectionKeys, ThePaperFileIsIdeal) {
  const Scenario s = load_scenario_file(kPaperYaml);
  EXPECT_EQ(s.seed, 0u);
  EXPECT_EQ(dump(s.imperfections), dump(Imperfections{}));
}

TEST(ImperfectionKeys, EmptySectionsAreTheDefaults) {
  const Scenario s = load(kValid + "network:\nsensing:\nclocks:\n");
  EXPECT_EQ(dump(s.imperfections), dump(Imperfections{}));
  EXPECT_EQ(dump(load(kValid + "network: {}\nsensing: {}\n").imperfections), dump(Imperfections{}));
  EXPECT_EQ(dump(load(edit(kValid, "graph:\n", "graph:\n  schedule:\n")).imperfections),
            dump(Imperfections{}));
}

TEST(ImperfectionKeys, TheStaticScenarioIsUnchangedByTheNewCode) {
  // Everything but the imperfections is what it was: the graph is graph.edges.
  const Scenario s = load(kValid);
  ASSERT_EQ(s.graph.edges().size(), 2u);
  EXPECT_EQ(s.graph.edges()[1].weight, 2.0);
}

// ---- seed ----------------------------------------------------------------------------------

TEST(ImperfectionKeys, Seed) {
  EXPECT_EQ(load(kValid + "seed: 7\n").seed, 7u);
  EXPECT_EQ(load(kValid + "seed: 0\n").seed, 0u);
  EXPECT_EQ(load(kValid + "seed: 18446744073709551615\n").seed, 18446744073709551615ULL);
}

// ---- network ------------------------------------------------------------------------------

TEST(ImperfectionKeys, ConstantDelay) {
  const NetworkSpec n = load(kValid + "network:\n  delay: 0.02\n").imperfections.network;
  EXPECT_EQ(n.delay_s.lo, 0.02);
  EXPECT_EQ(n.delay_s.hi, 0.02);
  EXPECT_TRUE(n.delay_s.constant());
  EXPECT_TRUE(n.has_delay());
  EXPECT_FALSE(n.has_loss());
  EXPECT_EQ(n.compensation, Compensation::none);
}

TEST(ImperfectionKeys, DelayAsAnExpressionAndZero) {
  EXPECT_EQ(load(kValid + "network: {delay: 1/50}\n").imperfections.network.delay_s.hi, 1.0 / 50);
  const NetworkSpec zero = load(kValid + "network: {delay: 0}\n").imperfections.network;
  EXPECT_FALSE(zero.has_delay());
  EXPECT_TRUE(zero.ideal());
}

TEST(ImperfectionKeys, UniformDelay) {
  const NetworkSpec n = load(kValid + "network:\n  delay: {uniform: [0.01, 0.03]}\n").imperfections.network;
  EXPECT_EQ(n.delay_s.lo, 0.01);
  EXPECT_EQ(n.delay_s.hi, 0.03);
  EXPECT_FALSE(n.delay_s.constant());
  const NetworkSpec degenerate =
      load(kValid + "network:\n  delay:\n    uniform: [0.05, 0.05]\n").imperfections.network;
  EXPECT_TRUE(degenerate.delay_s.constant());
  EXPECT_EQ(degenerate.delay_s.lo, 0.05);
}

TEST(ImperfectionKeys, BernoulliLoss) {
  const NetworkSpec n = load(kValid + "network:\n  loss: 0.3\n").imperfections.network;
  EXPECT_EQ(n.loss_model, LossModel::bernoulli);
  EXPECT_EQ(n.loss_probability, 0.3);
  EXPECT_FALSE(n.has_delay());
  // Loss 0 is written, so it is a (lossless) Bernoulli channel, not "no channel model".
  const NetworkSpec zero = load(kValid + "network:\n  loss: 0\n").imperfections.network;
  EXPECT_EQ(zero.loss_model, LossModel::bernoulli);
  EXPECT_EQ(zero.loss_probability, 0.0);
  EXPECT_EQ(load(kValid + "network:\n  loss: 1\n").imperfections.network.loss_probability, 1.0);
}

TEST(ImperfectionKeys, GilbertElliottLoss) {
  const NetworkSpec n =
      load(kValid +
           "network:\n  loss:\n    gilbert_elliott: {p_gb: 0.05, p_bg: 0.5, loss_good: 0.01, loss_bad: 0.9}\n")
          .imperfections.network;
  EXPECT_EQ(n.loss_model, LossModel::gilbert_elliott);
  EXPECT_EQ(n.gilbert_elliott.p_gb, 0.05);
  EXPECT_EQ(n.gilbert_elliott.p_bg, 0.5);
  EXPECT_EQ(n.gilbert_elliott.loss_good, 0.01);
  EXPECT_EQ(n.gilbert_elliott.loss_bad, 0.9);
  EXPECT_EQ(n.loss_probability, 0.0);
}

TEST(ImperfectionKeys, GilbertElliottStateLossesDefaultToTheGilbertModel) {
  const NetworkSpec n =
      load(kValid + "network: {loss: {gilbert_elliott: {p_gb: 0.1, p_bg: 0.4}}}\n").imperfections.network;
  EXPECT_EQ(n.gilbert_elliott.p_gb, 0.1);
  EXPECT_EQ(n.gilbert_elliott.p_bg, 0.4);
  EXPECT_EQ(n.gilbert_elliott.loss_good, 0.0);
  EXPECT_EQ(n.gilbert_elliott.loss_bad, 1.0);
}

TEST(ImperfectionKeys, Compensation) {
  EXPECT_EQ(load(kValid + "network: {compensation: leader}\n").imperfections.network.compensation,
            Compensation::leader);
  EXPECT_FALSE(load(kValid + "network: {compensation: leader}\n").imperfections.ideal());
  EXPECT_EQ(load(kValid + "network: {compensation: none}\n").imperfections.network.compensation,
            Compensation::none);
}

TEST(ImperfectionKeys, AllNetworkKeysTogether) {
  const NetworkSpec n =
      load(kValid + "network:\n  delay: 0.04\n  loss: 0.25\n  compensation: leader\n").imperfections.network;
  EXPECT_EQ(n.delay_s.hi, 0.04);
  EXPECT_EQ(n.loss_probability, 0.25);
  EXPECT_EQ(n.compensation, Compensation::leader);
}

// ---- sensing --------------------------------------------------------------------------------

TEST(ImperfectionKeys, NoiseOneSigmaForAll) {
  const SensingNoise s = load(kValid + "sensing:\n  noise: 0.01\n").imperfections.noise;
  EXPECT_EQ(s.sigma_x, 0.01);
  EXPECT_EQ(s.sigma_y, 0.01);
  EXPECT_EQ(s.sigma_theta, 0.01);
  EXPECT_TRUE(s.any());
}

TEST(ImperfectionKeys, NoisePerCoordinateMissingOnesZero) {
  const SensingNoise s = load(kValid + "sensing:\n  noise: {x: 0.02, theta: pi/180}\n").imperfections.noise;
  EXPECT_EQ(s.sigma_x, 0.02);
  EXPECT_EQ(s.sigma_y, 0.0);
  EXPECT_EQ(s.sigma_theta, std::numbers::pi / 180);
  const SensingNoise all = load(kValid + "sensing:\n  noise: {x: 1e-3, y: 2e-3, theta: 3e-3}\n").imperfections.noise;
  EXPECT_EQ(all.sigma_y, 2e-3);
  EXPECT_EQ(all.sigma_theta, 3e-3);
}

// ---- clocks -----------------------------------------------------------------------------------

/// What docs/scenario-format.md says robot i's draws are, written out independently.
std::pair<double, double> documented_draws(std::uint64_t seed, int robot) {
  SplitMix64 rng(derive_seed(derive_seed(seed, 0x636C6F636BULL), static_cast<std::uint64_t>(robot)));
  const double u_phase = rng.uniform();
  const double u_drift = rng.uniform();
  return {u_phase, u_drift};
}

TEST(ImperfectionKeys, ClocksGivenAsNumbersAreTheSameForEveryRobot) {
  const ClocksSpec c =
      load(kValid + "clocks:\n  phase: 0.01\n  drift_ppm: -20\n  jitter: 0.0005\n").imperfections.clocks;
  ASSERT_EQ(c.robots.size(), 2u);
  for (const RobotClock& r : c.robots) {
    EXPECT_EQ(r.phase_s, 0.01);
    EXPECT_EQ(r.drift_ppm, -20.0);
    EXPECT_EQ(r.jitter_s, 0.0005);
  }
  EXPECT_FALSE(c.ideal());
}

TEST(ImperfectionKeys, ClocksDrawnFromTheSeedByTheDocumentedStream) {
  const std::string yaml = kValid + "seed: 7\nclocks:\n  phase: {uniform: [0, 0.04]}\n"
                                    "  drift_ppm: {uniform: [-50, 50]}\n";
  const ClocksSpec c = load(yaml).imperfections.clocks;
  ASSERT_EQ(c.robots.size(), 2u);
  for (int i = 1; i <= 2; ++i) {
    const auto [u_phase, u_drift] = documented_draws(7, i);
    const RobotClock& r = c.robots[static_cast<std::size_t>(i - 1)];
    EXPECT_EQ(r.phase_s, 0.0 + (0.04 - 0.0) * u_phase) << "robot " << i;
    EXPECT_EQ(r.drift_ppm, -50.0 + (50.0 - -50.0) * u_drift) << "robot " << i;
    EXPECT_GE(r.phase_s, 0.0);
    EXPECT_LT(r.phase_s, 0.04);
    EXPECT_EQ(r.jitter_s, 0.0);
  }
  EXPECT_NE(c.robots[0].phase_s, c.robots[1].phase_s);
  // The same seed gives the same clocks; another seed other clocks.
  EXPECT_EQ(dump(load(yaml).imperfections), dump(load(yaml).imperfections));
  const ClocksSpec other = load(yaml, {"seed=8"}).imperfections.clocks;
  EXPECT_NE(other.robots[0].phase_s, c.robots[0].phase_s);
}

TEST(ImperfectionKeys, ChangingOneRangeLeavesTheOtherDrawsAlone) {
  const std::string base = kValid + "seed: 3\nclocks:\n  phase: {uniform: [0, 0.04]}\n"
                                    "  drift_ppm: {uniform: [-50, 50]}\n";
  const ClocksSpec a = load(base).imperfections.clocks;
  const ClocksSpec b = load(base, {"clocks.phase=0.02"}).imperfections.clocks;
  EXPECT_EQ(b.robots[0].phase_s, 0.02);
  EXPECT_EQ(b.robots[0].drift_ppm, a.robots[0].drift_ppm);
  EXPECT_EQ(b.robots[1].drift_ppm, a.robots[1].drift_ppm);
}

TEST(ImperfectionKeys, PerRobotClocksOverrideTheDrawnOnes) {
  const std::string yaml = kValid + "seed: 7\nclocks:\n  phase: {uniform: [0, 0.04]}\n"
                                    "  drift_ppm: {uniform: [-50, 50]}\n  jitter: 0.001\n"
                                    "  robots: [{id: 2, phase: 0.01, drift_ppm: 0, jitter: 0}]\n";
  const ClocksSpec c = load(yaml).imperfections.clocks;
  const auto [u_phase, u_drift] = documented_draws(7, 1);
  EXPECT_EQ(c.robots[0].phase_s, 0.04 * u_phase);
  EXPECT_EQ(c.robots[0].drift_ppm, -50.0 + 100.0 * u_drift);
  EXPECT_EQ(c.robots[0].jitter_s, 0.001);
  EXPECT_EQ(c.robots[1].phase_s, 0.01);
  EXPECT_EQ(c.robots[1].drift_ppm, 0.0);
  EXPECT_EQ(c.robots[1].jitter_s, 0.0);
}

TEST(ImperfectionKeys, PerRobotEntryMayNameOneValue) {
  const ClocksSpec c =
      load(kValid + "clocks:\n  phase: 0.02\n  robots:\n    - {id: 1, drift_ppm: 30}\n    - {id: 2}\n")
          .imperfections.clocks;
  EXPECT_EQ(c.robots[0].phase_s, 0.02);
  EXPECT_EQ(c.robots[0].drift_ppm, 30.0);
  EXPECT_EQ(c.robots[1].phase_s, 0.02);
  EXPECT_EQ(c.robots[1].drift_ppm, 0.0);
}

TEST(ImperfectionKeys, ClocksWithOnlyZerosAreIdeal) {
  const ClocksSpec c = load(kValid + "clocks: {phase: 0, drift_ppm: 0, jitter: 0}\n").imperfections.clocks;
  EXPECT_EQ(c.robots.size(), 2u);
  EXPECT_TRUE(c.ideal());
}

TEST(ImperfectionKeys, JitterJustBelowTheOrderingLimit) {
  // T0 = 0.1: the limit is 6 sigma < T0/2, sigma < 1/120.
  const ClocksSpec c = load(kValid + "clocks: {jitter: 0.0083}\n").imperfections.clocks;
  EXPECT_EQ(c.robots[1].jitter_s, 0.0083);
}

// ---- graph.schedule ---------------------------------------------------------------------------

TEST(ImperfectionKeys, ModesAndTheirUnionGraph) {
  const Scenario s = load(kModes);
  const GraphSchedule& g = s.imperfections.schedule;
  ASSERT_EQ(g.modes.size(), 2u);
  EXPECT_EQ(g.modes[0].from_s, 0.0);
  EXPECT_EQ(g.modes[1].from_s, 5.0);
  ASSERT_EQ(g.modes[0].edges.size(), 2u);
  EXPECT_EQ(g.modes[0].edges[1].from, 1);
  EXPECT_EQ(g.modes[0].edges[1].to, 2);
  EXPECT_EQ(g.modes[0].edges[1].weight, 2.0);
  ASSERT_EQ(g.modes[1].edges.size(), 3u);
  EXPECT_EQ(g.modes[1].edges[0].from, 0);
  EXPECT_EQ(g.modes[1].edges[0].to, 2);
  EXPECT_EQ(g.modes[1].edges[2].weight, 3.0);
  ASSERT_TRUE(g.repeat_s);
  EXPECT_EQ(*g.repeat_s, 8.0);
  EXPECT_FALSE(g.link_failures);
  EXPECT_FALSE(g.is_static());
  // The union, in order of first appearance, the first weight seen (1 -> 2 keeps 2.0, not 3).
  const std::vector<Edge>& u = s.graph.edges();
  ASSERT_EQ(u.size(), 4u);
  std::string listed;
  for (const Edge& e : u)
    listed += std::to_string(e.from) + ">" + std::to_string(e.to) + ":" + test::number(e.weight) + " ";
  EXPECT_EQ(listed, "0>1:1 1>2:2 0>2:1 2>1:1 ");
  EXPECT_TRUE(s.graph.has_spanning_tree_from_leader());
}

TEST(ImperfectionKeys, ModesWithoutRepeat) {
  const Scenario s = load(edit(kModes, "    repeat: 8\n", ""));
  EXPECT_FALSE(s.imperfections.schedule.repeat_s);
  EXPECT_EQ(s.imperfections.schedule.modes.size(), 2u);
}

TEST(ImperfectionKeys, AModeWithoutSpanningTreeIsAllowedWhenTheUnionHasOne) {
  // Mode 1 alone: 0 -> 2 only, robot 1 unreachable; the union reaches both.
  const Scenario s = load(edit(kModes, "[[0, 2], [2, 1], [1, 2, 3]]", "[[0, 2]]"));
  EXPECT_EQ(s.imperfections.schedule.modes[1].edges.size(), 1u);
  EXPECT_TRUE(s.graph.has_spanning_tree_from_leader());
  // An empty mode (every robot deaf) is allowed too.
  EXPECT_TRUE(load(edit(kModes, "[[0, 2], [2, 1], [1, 2, 3]]", "[]")).imperfections.schedule.modes[1].edges.empty());
}

TEST(ImperfectionKeys, UnionWithoutSpanningTreeLoadsWhenTheOptionsSaySo) {
  const std::string yaml = edit(edit(kModes, "[[0, 2], [2, 1], [1, 2, 3]]", "[[2, 1]]"),
                                "[[0, 1], [1, 2, 2.0]]", "[[1, 2]]");
  LoadOptions options;
  options.require_spanning_tree = false;
  const Scenario s = load_scenario_text(yaml, "t", {}, options);
  EXPECT_FALSE(s.graph.has_spanning_tree_from_leader());
}

TEST(ImperfectionKeys, LinkFailures) {
  const Scenario s =
      load(edit(kValid, "    - [1, 2, 2.0]\n", "    - [1, 2, 2.0]\n  schedule:\n    link_failures: {mean_up: 5, mean_down: 1}\n"));
  const GraphSchedule& g = s.imperfections.schedule;
  ASSERT_TRUE(g.link_failures);
  EXPECT_EQ(g.link_failures->mean_up_s, 5.0);
  EXPECT_EQ(g.link_failures->mean_down_s, 1.0);
  EXPECT_TRUE(g.modes.empty());
  EXPECT_FALSE(g.is_static());
  EXPECT_EQ(s.graph.edges().size(), 2u);  // the edges that fail are graph.edges
}

TEST(ImperfectionKeys, ScheduleBeforeEdgesInTheFile) {
  const Scenario s = load(edit(kValid, "graph:\n", "graph:\n  schedule: {link_failures: {mean_up: 2, mean_down: 0.5}}\n"));
  EXPECT_EQ(s.imperfections.schedule.link_failures->mean_down_s, 0.5);
}

// ---- overrides: --set reaches every key ---------------------------------------------------------

/// The override gives what the same edit of the file gives, and differs from the base.
void expect_same_as_edit(const std::string& base, const std::vector<std::string>& overrides,
                         const std::string& edited) {
  const std::string with = dump(load(base, overrides));
  EXPECT_EQ(with, dump(load(edited)));
  EXPECT_NE(with, dump(load(base)));
}

TEST(ImperfectionOverrides, SeedAndNewSections) {
  expect_same_as_edit(kValid, {"seed=3"}, kValid + "seed: 3\n");
  expect_same_as_edit(kValid, {"network.loss=0.3"}, kValid + "network: {loss: 0.3}\n");
  expect_same_as_edit(kValid, {"network.delay=0.05"}, kValid + "network: {delay: 0.05}\n");
  expect_same_as_edit(kValid, {"network.compensation=leader"}, kValid + "network: {compensation: leader}\n");
  expect_same_as_edit(kValid, {"sensing.noise=1e-3"}, kValid + "sensing: {noise: 1e-3}\n");
  expect_same_as_edit(kValid, {"sensing.noise.theta=0.01"}, kValid + "sensing: {noise: {theta: 0.01}}\n");
  expect_same_as_edit(kValid, {"clocks.jitter=0.001"}, kValid + "clocks: {jitter: 0.001}\n");
  expect_same_as_edit(kValid, {"network.delay={uniform: [0, 0.1]}"},
                      kValid + "network: {delay: {uniform: [0, 0.1]}}\n");
  expect_same_as_edit(kValid, {"network.loss.gilbert_elliott={p_gb: 0.1, p_bg: 0.5}"},
                      kValid + "network: {loss: {gilbert_elliott: {p_gb: 0.1, p_bg: 0.5}}}\n");
}

TEST(ImperfectionOverrides, InsideExistingMaps) {
  const std::string ge = kValid + "network:\n  loss:\n    gilbert_elliott: {p_gb: 0.05, p_bg: 0.5}\n";
  expect_same_as_edit(ge, {"network.loss.gilbert_elliott.p_gb=0.2"}, edit(ge, "p_gb: 0.05", "p_gb: 0.2"));
  expect_same_as_edit(ge, {"network.loss.gilbert_elliott.loss_bad=0.7"},
                      edit(ge, "p_bg: 0.5}", "p_bg: 0.5, loss_bad: 0.7}"));
  const std::string clocks = kValid + "clocks:\n  phase: {uniform: [0, 0.04]}\n  drift_ppm: {uniform: [-50, 50]}\n"
                                      "  robots: [{id: 2, phase: 0.01}]\n";
  expect_same_as_edit(clocks, {"clocks.phase.uniform[1]=0.02"}, edit(clocks, "[0, 0.04]", "[0, 0.02]"));
  expect_same_as_edit(clocks, {"clocks.drift_ppm.uniform[0]=-10"}, edit(clocks, "[-50, 50]", "[-10, 50]"));
  expect_same_as_edit(clocks, {"clocks.robots[0].phase=0.03"}, edit(clocks, "phase: 0.01", "phase: 0.03"));
  const std::string delay = kValid + "network:\n  delay: {uniform: [0.01, 0.03]}\n";
  expect_same_as_edit(delay, {"network.delay.uniform[0]=0"}, edit(delay, "[0.01, 0.03]", "[0, 0.03]"));
}

TEST(ImperfectionOverrides, Schedule) {
  expect_same_as_edit(kModes, {"graph.schedule.repeat=20"}, edit(kModes, "repeat: 8", "repeat: 20"));
  expect_same_as_edit(kModes, {"graph.schedule.modes[1].from=2.5"}, edit(kModes, "from: 5", "from: 2.5"));
  expect_same_as_edit(kModes, {"graph.schedule.modes[1].edges[0]=[0,2,4]"}, edit(kModes, "[[0, 2],", "[[0, 2, 4],"));
  expect_same_as_edit(kValid, {"graph.schedule.link_failures={mean_up: 5, mean_down: 1}"},
                      edit(kValid, "graph:\n", "graph:\n  schedule: {link_failures: {mean_up: 5, mean_down: 1}}\n"));
}

// ---- cotrack sweep --param: the Sweep passes "key=value" with each grid value ---------------------

/// The scenarios a sweep over `param` loads, one per grid point.
std::vector<Scenario> swept(const std::string& base, const std::string& param) {
  std::vector<Scenario> loaded;
  SweepSpec spec;
  spec.load = [&](const std::vector<std::string>& overrides) {
    loaded.push_back(load(base, overrides));
    return loaded.back();
  };
  spec.params = {parse_sweep_param(param)};
  const Sweep sweep(spec);
  EXPECT_EQ(loaded.size(), sweep.grid_size());
  return loaded;
}

TEST(ImperfectionSweep, Loss) {
  const std::vector<Scenario> s = swept(kValid, "network.loss=0:0.6:13");
  ASSERT_EQ(s.size(), 13u);
  const std::vector<double> values = parse_sweep_param("network.loss=0:0.6:13").values();
  for (std::size_t j = 0; j < s.size(); ++j) {
    EXPECT_EQ(s[j].imperfections.network.loss_model, LossModel::bernoulli);
    EXPECT_EQ(s[j].imperfections.network.loss_probability, values[j]);
  }
  EXPECT_EQ(s.back().imperfections.network.loss_probability, 0.6);
}

TEST(ImperfectionSweep, Delay) {
  const std::vector<Scenario> s = swept(kValid, "network.delay=0:0.2:11");
  ASSERT_EQ(s.size(), 11u);
  EXPECT_EQ(s[0].imperfections.network.delay_s.hi, 0.0);
  EXPECT_EQ(s[10].imperfections.network.delay_s.lo, 0.2);
  EXPECT_EQ(s[10].imperfections.network.delay_s.hi, 0.2);
}

TEST(ImperfectionSweep, LogNoise) {
  const std::vector<Scenario> s = swept(kValid, "sensing.noise=1e-4:1e-1:7:log");
  ASSERT_EQ(s.size(), 7u);
  const std::vector<double> values = parse_sweep_param("sensing.noise=1e-4:1e-1:7:log").values();
  for (std::size_t j = 0; j < s.size(); ++j) {
    EXPECT_EQ(s[j].imperfections.noise.sigma_x, values[j]);
    EXPECT_EQ(s[j].imperfections.noise.sigma_theta, values[j]);
  }
  EXPECT_EQ(s[0].imperfections.noise.sigma_y, 1e-4);
  EXPECT_EQ(s[6].imperfections.noise.sigma_y, 1e-1);
}

TEST(ImperfectionSweep, PhaseRangeUpperEnd) {
  const std::string base = kValid + "clocks:\n  phase: {uniform: [0, 0.04]}\n";
  const std::vector<Scenario> s = swept(base, "clocks.phase.uniform[1]=0:0.04:5");
  ASSERT_EQ(s.size(), 5u);
  for (const RobotClock& c : s[0].imperfections.clocks.robots) EXPECT_EQ(c.phase_s, 0.0);
  for (std::size_t j = 1; j < s.size(); ++j)
    for (const RobotClock& c : s[j].imperfections.clocks.robots) {
      EXPECT_GE(c.phase_s, 0.0);
      EXPECT_LT(c.phase_s, 0.01 * static_cast<double>(j));
    }
}

TEST(ImperfectionSweep, Repeat) {
  const std::vector<Scenario> s = swept(kModes, "graph.schedule.repeat=10:30:3");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(*s[0].imperfections.schedule.repeat_s, 10.0);
  EXPECT_EQ(*s[1].imperfections.schedule.repeat_s, 20.0);
  EXPECT_EQ(*s[2].imperfections.schedule.repeat_s, 30.0);
}

TEST(ImperfectionSweep, Seed) {
  const std::vector<Scenario> s = swept(kValid, "seed=0:4:5");
  ASSERT_EQ(s.size(), 5u);
  for (std::size_t j = 0; j < s.size(); ++j) EXPECT_EQ(s[j].seed, j);
}

}  // namespace
}  // namespace cotrack

namespace cotrack {
namespace {

TEST(RuntimeKeys, AreReadAndBadOnesNamed) {
  const std::string base = std::string(R"(name: t
leader: {pose: [0, 0, 0], v: "1", omega: "0.5"}
robots: [{id: 1, pose: [0, 1, 0]}]
graph: {edges: [[0, 1]]}
controller: {law: sampled, kv: 1, komega: 0.5, period: 0.04}
simulation: {t_final: 1}
)");
  const Scenario s = load_scenario_text(base + "runtime: {gather: 0.002, stale_after: 0.5, odom_timeout: 1, initial_branch: as-is}\n", "rt.yaml");
  EXPECT_EQ(*s.runtime.gather_s, 0.002);
  EXPECT_EQ(s.runtime.stale_after(0.04), 0.5);
  EXPECT_EQ(s.runtime.odom_timeout(0.04), 1.0);
  EXPECT_EQ(s.runtime.initial_branch, InitialBranch::as_is);
  const Scenario d = load_scenario_text(base, "rt.yaml");
  EXPECT_NEAR(d.runtime.gather(0.04), 0.004, 1e-18);  // T0/10
  EXPECT_NEAR(d.runtime.stale_after(0.04), 0.12, 1e-15);  // 3·T0
  EXPECT_EQ(d.runtime.initial_branch, InitialBranch::nearest_leader);
  try {
    load_scenario_text(base + "runtime: {initial_branch: nearest}\n", "rt.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "runtime.initial_branch");
    EXPECT_EQ(e.where().line, 7);
  }
  EXPECT_TRUE(d.runtime.accept_foreign);  // the default: foreign writers reported, not refused
  EXPECT_FALSE(load_scenario_text(base + "runtime: {accept_foreign: false}\n", "rt.yaml").runtime.accept_foreign);
  EXPECT_TRUE(load_scenario_text(base + "runtime: {accept_foreign: True}\n", "rt.yaml").runtime.accept_foreign);
  try {
    load_scenario_text(base + "runtime: {accept_foreign: no}\n", "rt.yaml");  // YAML 1.1's boolean, not 1.2's
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "runtime.accept_foreign");
    EXPECT_EQ(e.where().line, 7);
  }
  EXPECT_THROW(load_scenario_text(base + "runtime: {stale_after: -1}\n", "rt.yaml"), InputError);
  EXPECT_THROW(load_scenario_text(base + "runtime: {gather: 1, wait: 2}\n", "rt.yaml"), InputError);
}

}  // namespace
}  // namespace cotrack
