// Bad values of the imperfection keys: each an InputError naming file, 1-based line, dotted
// key and what was expected. Base texts: test::kValid (19 lines, T0 = 0.1 s, robots 1 and 2;
// appended keys start at line 20) and kModes (its graph a schedule of two modes).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cotrack/io/scenario_file.hpp"
#include "io/scenario_test_support.hpp"

namespace cotrack {
namespace {

using test::edit;
using test::error_of;
using test::fails_at;
using test::kValid;
using test::located;

const std::string kModes = edit(kValid, "  edges:\n    - [0, 1]\n    - [1, 2, 2.0]\n",
                                "  schedule:\n"                           // 10
                                "    modes:\n"                            // 11
                                "      - from: 0\n"                       // 12
                                "        edges: [[0, 1], [1, 2, 2.0]]\n"  // 13
                                "      - from: 5\n"                       // 14
                                "        edges: [[0, 2], [2, 1]]\n"       // 15
                                "    repeat: 8\n");                       // 16

// ---- seed ------------------------------------------------------------------------------------

TEST(SeedErrors, Negative) {
  EXPECT_TRUE(fails_at(kValid + "seed: -1\n", 20, "seed", "expected the seed (an integer >= 0), got '-1'"));
}

TEST(SeedErrors, NotAnInteger) {
  EXPECT_TRUE(fails_at(kValid + "seed: 1.5\n", 20, "seed", "an integer >= 0), got '1.5'"));
  EXPECT_TRUE(fails_at(kValid + "seed: lucky\n", 20, "seed", "got 'lucky'"));
  EXPECT_TRUE(fails_at(kValid + "seed: [1]\n", 20, "seed", "got a list of 1 item"));
}

TEST(SeedErrors, TooLarge) {
  EXPECT_TRUE(fails_at(kValid + "seed: 18446744073709551616\n", 20, "seed", "< 2^64"));
}

TEST(SeedErrors, Empty) {
  EXPECT_TRUE(fails_at(kValid + "seed:\n", 20, "seed", "got nothing (null)"));
}

// ---- network -----------------------------------------------------------------------------------

TEST(NetworkErrors, NegativeDelay) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  delay: -0.01\n", 21, "network.delay",
                       "expected a delay (seconds) >= 0, got -0.01"));
}

TEST(NetworkErrors, UniformDelayWithAGreaterThanB) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  delay: {uniform: [0.2, 0.1]}\n", 21, "network.delay.uniform",
                       "expected a <= b in uniform: [a, b], got a = 0.2 > b = 0.1"));
}

TEST(NetworkErrors, UniformDelayNegativeEnd) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  delay: {uniform: [-0.1, 0.1]}\n", 21,
                       "network.delay.uniform[0]", ">= 0, got -0.1"));
}

TEST(NetworkErrors, UniformOfOneNumber) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  delay: {uniform: [0.1]}\n", 21, "network.delay.uniform",
                       "expected a list of 2 numbers [a, b], got a list of 1 item"));
}

TEST(NetworkErrors, DelayIsAList) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  delay: [0, 1]\n", 21, "network.delay",
                       "expected a delay in seconds: a number or {uniform: [a, b]}, got a list of 2 items"));
}

TEST(NetworkErrors, UnknownDistribution) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  delay: {normal: [0, 1]}\n", 21, "network.delay.normal",
                       "unknown key 'normal'; expected one of uniform"));
}

TEST(NetworkErrors, LossAboveOne) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  loss: 1.5\n", 21, "network.loss",
                       "expected a loss probability per message, a probability in [0, 1], got 1.5"));
}

TEST(NetworkErrors, LossNegative) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  loss: -0.1\n", 21, "network.loss", "in [0, 1], got -0.1"));
}

TEST(NetworkErrors, LossIsAList) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  loss: [0.1]\n", 21, "network.loss",
                       "expected a loss probability in [0, 1] or {gilbert_elliott:"));
}

TEST(NetworkErrors, GilbertElliottProbabilityOutOfRange) {
  const std::string yaml = kValid + "network:\n  loss:\n    gilbert_elliott:\n      p_gb: 1.5\n      p_bg: 0.5\n";
  EXPECT_TRUE(fails_at(yaml, 23, "network.loss.gilbert_elliott.p_gb", "in [0, 1], got 1.5"));
  EXPECT_TRUE(fails_at(edit(yaml, "p_gb: 1.5", "p_gb: 0.5\n      loss_bad: 2"), 24,
                       "network.loss.gilbert_elliott.loss_bad", "in [0, 1], got 2"));
}

TEST(NetworkErrors, GilbertElliottMissingTransition) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  loss:\n    gilbert_elliott:\n      p_gb: 0.5\n", 23,
                       "network.loss.gilbert_elliott.p_bg", "missing required key 'p_bg'"));
}

TEST(NetworkErrors, GilbertElliottUnknownKey) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  loss: {gilbert_elliott: {p_gb: 0.1, p_bg: 0.5, p_bb: 0}}\n", 21,
                       "network.loss.gilbert_elliott.p_bb",
                       "unknown key 'p_bb' (did you mean 'p_gb'?); expected one of p_gb, p_bg, loss_good, loss_bad"));
}

TEST(NetworkErrors, LossMapWithoutModel) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  loss: {bursts: 1}\n", 21, "network.loss.bursts",
                       "expected one of gilbert_elliott"));
}

TEST(NetworkErrors, UnknownCompensationListsTheValidOnes) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  compensation: smith\n", 21, "network.compensation",
                       "unknown compensation 'smith'; expected one of none, leader"));
  EXPECT_TRUE(fails_at(kValid + "network:\n  compensation: leeder\n", 21, "network.compensation",
                       "(did you mean 'leader'?)"));
}

TEST(NetworkErrors, UnknownKey) {
  EXPECT_TRUE(fails_at(kValid + "network:\n  dealy: 0.1\n", 21, "network.dealy",
                       "unknown key 'dealy' (did you mean 'delay'?); expected one of delay, loss, compensation"));
}

TEST(NetworkErrors, NotAMap) {
  EXPECT_TRUE(fails_at(kValid + "network: 0.1\n", 20, "network", "expected a map with keys delay, loss, compensation"));
}

// ---- sensing --------------------------------------------------------------------------------------

TEST(SensingErrors, NegativeSigma) {
  EXPECT_TRUE(fails_at(kValid + "sensing:\n  noise: -0.01\n", 21, "sensing.noise", ">= 0, got -0.01"));
}

TEST(SensingErrors, NegativeSigmaOfOneCoordinate) {
  EXPECT_TRUE(fails_at(kValid + "sensing:\n  noise:\n    x: 0.01\n    theta: -pi/180\n", 23,
                       "sensing.noise.theta", "expected a noise sigma (rad) >= 0, got '-pi/180' = -0.017"));
}

TEST(SensingErrors, UnknownCoordinate) {
  EXPECT_TRUE(fails_at(kValid + "sensing:\n  noise: {x: 0.01, z: 0.01}\n", 21, "sensing.noise.z",
                       "unknown key 'z'; expected one of x, y, theta"));
}

TEST(SensingErrors, UnknownKey) {
  EXPECT_TRUE(fails_at(kValid + "sensing:\n  nois: 0.01\n", 21, "sensing.nois", "(did you mean 'noise'?)"));
}

// ---- clocks ----------------------------------------------------------------------------------------

TEST(ClockErrors, UnknownRobotId) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  robots:\n    - {id: 3, phase: 0.01}\n", 22, "clocks.robots[0].id",
                       "unknown robot id 3; the robots are 1..2"));
}

TEST(ClockErrors, DuplicateRobot) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  robots:\n    - {id: 2, phase: 0.01}\n    - {id: 2, jitter: 0}\n", 23,
                       "clocks.robots[1].id", "duplicate clock for robot 2 (also clocks.robots[0] (line 22))"));
}

TEST(ClockErrors, EntryWithoutId) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  robots:\n    - {phase: 0.01}\n", 22, "clocks.robots[0].id",
                       "missing required key 'id'"));
}

TEST(ClockErrors, UnknownKeyInAnEntry) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  robots:\n    - {id: 1, offset: 0.01}\n", 22, "clocks.robots[0].offset",
                       "expected one of id, phase, drift_ppm, jitter"));
}

TEST(ClockErrors, UnknownKey) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  drift: 10\n", 21, "clocks.drift",
                       "unknown key 'drift' (did you mean 'drift_ppm'?); expected one of phase, drift_ppm, jitter, robots"));
}

TEST(ClockErrors, NegativePhase) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  phase: -0.01\n", 21, "clocks.phase", "expected a clock phase (seconds) >= 0"));
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  phase: {uniform: [-0.01, 0.01]}\n", 21, "clocks.phase.uniform[0]",
                       "expected a clock phase (seconds) >= 0"));
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  robots: [{id: 1, phase: -1}]\n", 21, "clocks.robots[0].phase", ">= 0"));
}

TEST(ClockErrors, PhaseRangeAGreaterThanB) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  phase: {uniform: [0.04, 0]}\n", 21, "clocks.phase.uniform",
                       "a = 0.04 > b = 0"));
}

TEST(ClockErrors, DriftThatStopsTheClock) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  drift_ppm: -1e6\n", 21, "clocks.drift_ppm", "|drift| < 1e6"));
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  drift_ppm: {uniform: [0, 2e6]}\n", 21, "clocks.drift_ppm.uniform[1]",
                       "|drift| < 1e6"));
}

TEST(ClockErrors, NegativeJitter) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  jitter: -0.001\n", 21, "clocks.jitter", "expected a jitter sigma (seconds) >= 0"));
}

TEST(ClockErrors, JitterThatCouldReorderSamples) {
  // T0 = 0.1: 6 sigma must stay below T0/2.
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  jitter: 0.01\n", 21, "clocks.jitter",
                       "jitter 0.01 s could reorder robot 1's samples: expected 6*jitter < T0*(1 + drift*1e-6)/2"));
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  robots: [{id: 2, jitter: 0.0084}]\n", 21, "clocks.robots[0].jitter",
                       "could reorder robot 2's samples"));
}

TEST(ClockErrors, JitterLimitUsesTheSlowestDrawableDrift) {
  // 0.0083 is allowed at drift 0 (limit 1/120 = 0.008333); with drift down to -5000 ppm the
  // period can be 0.0995 s and the limit 0.0082917: refused whatever the seed draws.
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  drift_ppm: {uniform: [-5000, 5000]}\n  jitter: 0.0083\n", 22,
                       "clocks.jitter", "drift -5000 ppm"));
}

TEST(ClockErrors, ClocksNeedASampledLaw) {
  EXPECT_TRUE(fails_at(edit(kValid, "law: sampled", "law: continuous") + "clocks:\n  phase: 0.01\n", 21, "clocks",
                       "controller.law is continuous, which does not sample"));
}

TEST(ClockErrors, RobotsIsNotAList) {
  EXPECT_TRUE(fails_at(kValid + "clocks:\n  robots: {id: 1}\n", 21, "clocks.robots", "expected a list of per-robot clocks"));
}

// ---- graph.schedule ----------------------------------------------------------------------------------

TEST(ScheduleErrors, TheBaseLoads) {
  EXPECT_NO_THROW(load_scenario_text(kModes, "test.yaml"));
}

TEST(ScheduleErrors, ModeEdgeNamesAnUnknownRobot) {
  EXPECT_TRUE(fails_at(edit(kModes, "[[0, 2], [2, 1]]", "[[0, 3], [2, 1]]"), 15, "graph.schedule.modes[1].edges[0]",
                       "edge 0 -> 3 ends at unknown node 3"));
}

TEST(ScheduleErrors, ModeEdgesAreCheckedLikeGraphEdges) {
  EXPECT_TRUE(fails_at(edit(kModes, "[[0, 2], [2, 1]]", "[[0, 2], [2, 2]]"), 15, "graph.schedule.modes[1].edges[1]",
                       "self-loop 2 -> 2"));
  EXPECT_TRUE(fails_at(edit(kModes, "[[0, 2], [2, 1]]", "[[0, 2], [0, 2, 3]]"), 15, "graph.schedule.modes[1].edges[1]",
                       "duplicate edge 0 -> 2 (also graph.schedule.modes[1].edges[0] (line 15))"));
  EXPECT_TRUE(fails_at(edit(kModes, "[[0, 2], [2, 1]]", "[[0, 2], [2, 1, 0]]"), 15, "graph.schedule.modes[1].edges[1]",
                       "expected the edge weight a_ij > 0, got 0"));
  EXPECT_TRUE(fails_at(edit(kModes, "[[0, 2], [2, 1]]", "[[0, 2], [2, 0]]"), 15, "graph.schedule.modes[1].edges[1]",
                       "ends at the leader"));
  EXPECT_TRUE(fails_at(edit(kModes, "[[0, 2], [2, 1]]", "{0: 2}"), 15, "graph.schedule.modes[1].edges",
                       "expected a list of edges"));
}

TEST(ScheduleErrors, ModesOutOfTimeOrder) {
  EXPECT_TRUE(fails_at(edit(kModes, "from: 5", "from: 0"), 14, "graph.schedule.modes[1].from",
                       "modes must be in time order: from 0 is not after graph.schedule.modes[0].from = 0"));
}

TEST(ScheduleErrors, FirstModeNotAtZero) {
  EXPECT_TRUE(fails_at(edit(kModes, "from: 0", "from: 1"), 12, "graph.schedule.modes[0].from",
                       "the first mode must start at 0"));
}

TEST(ScheduleErrors, NegativeFrom) {
  EXPECT_TRUE(fails_at(edit(kModes, "from: 5", "from: -5"), 14, "graph.schedule.modes[1].from", ">= 0, got -5"));
}

TEST(ScheduleErrors, RepeatNotAfterTheLastMode) {
  EXPECT_TRUE(fails_at(edit(kModes, "repeat: 8", "repeat: 5"), 16, "graph.schedule.repeat",
                       "expected a repeat period longer than the last mode's start (graph.schedule.modes[1].from = 5), got 5"));
  EXPECT_TRUE(fails_at(edit(kModes, "repeat: 8", "repeat: 0"), 16, "graph.schedule.repeat", "> 0, got 0"));
}

TEST(ScheduleErrors, RepeatWithoutModes) {
  EXPECT_TRUE(fails_at(edit(kValid, "graph:\n", "graph:\n  schedule: {repeat: 10}\n"), 10, "graph.schedule.repeat",
                       "repeat is the period of a list of modes"));
}

TEST(ScheduleErrors, ModesAndLinkFailuresTogether) {
  EXPECT_TRUE(fails_at(edit(kModes, "    repeat: 8\n", "    link_failures: {mean_up: 5, mean_down: 1}\n"), 16,
                       "graph.schedule.link_failures", "modes and link_failures exclude each other"));
}

TEST(ScheduleErrors, ModesAndGraphEdgesTogether) {
  EXPECT_TRUE(fails_at(edit(kModes, "graph:\n", "graph:\n  edges: [[0, 1], [1, 2]]\n"), 13, "graph.schedule.modes",
                       "graph.edges and graph.schedule.modes exclude each other"));
}

TEST(ScheduleErrors, UnionWithoutSpanningTree) {
  const std::string yaml = edit(edit(kModes, "[[0, 2], [2, 1]]", "[[2, 1]]"), "[[0, 1], [1, 2, 2.0]]", "[[1, 2]]");
  EXPECT_TRUE(fails_at(yaml, 12, "graph.schedule.modes",
                       "in the union of the modes' edges, robots 1, 2 cannot be reached from the leader (node 0)"));
}

TEST(ScheduleErrors, EmptyListOfModes) {
  EXPECT_TRUE(fails_at(edit(kValid, "graph:\n  edges:\n    - [0, 1]\n    - [1, 2, 2.0]\n", "graph:\n  schedule: {modes: []}\n"),
                       10, "graph.schedule.modes", "expected at least one mode"));
}

TEST(ScheduleErrors, ModeMissingItsEdges) {
  EXPECT_TRUE(fails_at(edit(kModes, "      - from: 5\n        edges: [[0, 2], [2, 1]]\n", "      - from: 5\n"), 14,
                       "graph.schedule.modes[1].edges", "missing required key 'edges'"));
}

TEST(ScheduleErrors, UnknownKeys) {
  EXPECT_TRUE(fails_at(edit(kModes, "from: 5", "form: 5"), 14, "graph.schedule.modes[1].form",
                       "unknown key 'form' (did you mean 'from'?); expected one of from, edges"));
  EXPECT_TRUE(fails_at(edit(kModes, "repeat: 8", "period: 8"), 16, "graph.schedule.period",
                       "expected one of modes, repeat, link_failures"));
}

TEST(ScheduleErrors, NoEdgesAndNoModes) {
  EXPECT_TRUE(fails_at(edit(kValid, "graph:\n  edges:\n    - [0, 1]\n    - [1, 2, 2.0]\n",
                            "graph:\n  schedule: {link_failures: {mean_up: 5, mean_down: 1}}\n"),
                       10, "graph.edges", "missing required key 'edges'; expected a list of edges [from, to, weight] (or graph.schedule.modes)"));
}

TEST(ScheduleErrors, LinkFailureTimesMustBePositive) {
  const std::string yaml =
      edit(kValid, "graph:\n", "graph:\n  schedule:\n    link_failures:\n      mean_up: 5\n      mean_down: 0\n");
  EXPECT_TRUE(fails_at(yaml, 13, "graph.schedule.link_failures.mean_down", "expected a mean down time (seconds) > 0, got 0"));
  EXPECT_TRUE(fails_at(edit(yaml, "mean_up: 5", "mean_up: -1"), 12, "graph.schedule.link_failures.mean_up", "> 0, got -1"));
}

TEST(ScheduleErrors, LinkFailuresMissingATime) {
  EXPECT_TRUE(fails_at(edit(kValid, "graph:\n", "graph:\n  schedule:\n    link_failures:\n      mean_up: 5\n"), 12,
                       "graph.schedule.link_failures.mean_down", "missing required key 'mean_down'"));
}

// ---- through --set ---------------------------------------------------------------------------------

TEST(ImperfectionOverrideErrors, BadValueIsReportedAtTheOverride) {
  EXPECT_TRUE(located(error_of(kValid, {"network.delay=-1"}), "--set", 0, "network.delay", ">= 0, got -1"));
  EXPECT_TRUE(located(error_of(kValid, {"network.loss=2"}), "--set", 0, "network.loss", "in [0, 1]"));
  EXPECT_TRUE(located(error_of(kValid, {"seed=-3"}), "--set", 0, "seed", "an integer >= 0"));
  EXPECT_TRUE(located(error_of(kModes, {"graph.schedule.repeat=1"}), "--set", 0, "graph.schedule.repeat",
                      "longer than the last mode's start"));
}

TEST(ImperfectionOverrideErrors, UnknownKeyIsReportedBeforeTheFileIsRead) {
  EXPECT_TRUE(located(error_of(kValid, {"network.dealy=0.1"}), "--set", 0, "network.dealy",
                      "unknown key 'dealy' in network (did you mean 'delay'?)"));
  EXPECT_TRUE(located(error_of(kValid, {"clocks.phase.normal=1"}), "--set", 0, "clocks.phase.normal",
                      "expected one of uniform"));
}

TEST(ImperfectionOverrideErrors, RangeEndOfAConstant) {
  EXPECT_TRUE(located(error_of(kValid + "clocks:\n  phase: 0.01\n", {"clocks.phase.uniform[1]=0.02"}), "--set", 0,
                      "clocks.phase.uniform[1]", "clocks.phase is a value in test.yaml line 21, not a map"));
}

}  // namespace
}  // namespace cotrack
