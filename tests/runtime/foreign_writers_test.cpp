// Foreign writers and implausible broadcasts without DDS (runtime/foreign_writers.hpp's
// classifier, runtime/plausibility.hpp): which writer a process expects on the topics it reads,
// and which broadcasts no sender could have sent.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cotrack/io/scenario_file.hpp"
#include "cotrack/runtime/foreign_writers.hpp"
#include "cotrack/runtime/plausibility.hpp"
#include "cotrack/sim/channel.hpp"
#include "cotrack/sim/closed_loop.hpp"

namespace rt = cotrack::runtime;
using rt::ForeignWriterClassifier;
using rt::Guid;
using rt::WatchedKind;
using rt::WriterVerdict;

namespace {

/// A GUID of participant `p` (its 12-byte prefix) and entity `e`.
Guid guid(std::uint8_t p, std::uint8_t e) {
  Guid g{};
  for (std::size_t i = 0; i < 12; ++i) g[i] = p;
  g[15] = e;
  return g;
}
Guid participant(std::uint8_t p) {
  Guid g = guid(p, 0);
  g[12] = 0, g[13] = 0, g[14] = 1, g[15] = 0xc1;
  return g;
}

const std::string kCmd3 = "rt/robot3/cmd_vel", kNode3 = "/robot3/cotrack_node";
const std::string kCast2 = "rt/robot2/cotrack/broadcast", kNode2 = "/robot2/cotrack_node";

rt::GraphEntry hosting(const std::string& node, std::vector<Guid> writers) {
  rt::GraphEntry e;
  e.writers_by_node[node] = std::move(writers);
  return e;
}

}  // namespace

TEST(ForeignWriterClassifier, TheOwnersWriterIsExpectedAndASecondBareWriterOnCmdVelIsForeignAfterTheGrace) {
  ForeignWriterClassifier c(1.0);
  c.watch(kCmd3, 3, kNode3, WatchedKind::cmd_vel);
  const Guid node = guid(1, 3), stranger = guid(9, 3);
  c.on_graph(participant(1), hosting(kNode3, {node}));
  c.on_matched(kCmd3, node, participant(1), 0.0);
  c.on_matched(kCmd3, stranger, participant(9), 5.0);  // no ros_discovery_info: a bare DDS program
  EXPECT_TRUE(c.update(5.5).empty());  // within its grace
  EXPECT_EQ(c.verdict(kCmd3, node), WriterVerdict::expected);
  EXPECT_EQ(c.verdict(kCmd3, stranger), WriterVerdict::undecided);
  // Strict mode takes only the owner's writer.
  EXPECT_TRUE(c.accepts(kCmd3, node));
  EXPECT_FALSE(c.accepts(kCmd3, stranger));
  const auto found = c.update(6.0);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].topic, kCmd3);
  EXPECT_EQ(found[0].writer, stranger);
  EXPECT_EQ(found[0].robot, 3);
  EXPECT_NE(found[0].why.find("second writer"), std::string::npos) << found[0].why;
  EXPECT_FALSE(c.accepts(kCmd3, stranger));
  EXPECT_TRUE(c.update(9.0).empty());  // said once
  EXPECT_EQ(c.found(), 1u);
  // The line names the topic and the writer.
  const std::string line = rt::foreign_writer_line(found[0]);
  EXPECT_NE(line.find(kCmd3), std::string::npos);
  EXPECT_NE(line.find(rt::guid_text(stranger)), std::string::npos);
}

TEST(ForeignWriterClassifier, ABareWriterAloneOnCmdVelIsPresumedAndBecomesForeignWhenTheNodeComes) {
  ForeignWriterClassifier c(1.0);
  c.watch(kCmd3, 3, kNode3, WatchedKind::cmd_vel);
  const Guid stranger = guid(9, 3), node = guid(1, 3);
  c.on_matched(kCmd3, stranger, participant(9), 0.0);
  EXPECT_TRUE(c.update(2.0).empty());
  EXPECT_EQ(c.verdict(kCmd3, stranger), WriterVerdict::presumed);  // the base's only driver: not reported
  EXPECT_EQ(c.found(), 0u);
  EXPECT_FALSE(c.accepts(kCmd3, stranger));  // but not expected: strict mode drops its commands
  // Robot 3's node appears: its writer is listed at once, the stranger is now a second writer.
  c.on_graph(participant(1), hosting(kNode3, {node}));
  c.on_matched(kCmd3, node, participant(1), 3.0);
  const auto found = c.update(3.0);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].writer, stranger);
  EXPECT_EQ(c.verdict(kCmd3, node), WriterVerdict::expected);
}

TEST(ForeignWriterClassifier, ABroadcastWriterThatIsNotTheSendersNodeIsForeign) {
  ForeignWriterClassifier c(1.0);
  c.watch(kCast2, 2, kNode2, WatchedKind::broadcast);
  const Guid node = guid(2, 1), bare = guid(8, 1), other_node = guid(4, 1);
  c.on_graph(participant(2), hosting(kNode2, {node}));
  c.on_graph(participant(4), hosting("/robot4/cotrack_node", {other_node}));  // robot 4's process
  c.on_matched(kCast2, node, participant(2), 0.0);
  c.on_matched(kCast2, bare, participant(8), 0.0);
  c.on_matched(kCast2, other_node, participant(4), 0.0);
  EXPECT_TRUE(c.update(0.5).empty());
  const auto found = c.update(1.0);
  ASSERT_EQ(found.size(), 2u);
  for (const auto& f : found) {
    EXPECT_NE(f.writer, node);
    EXPECT_EQ(f.robot, 2);
    EXPECT_NE(f.why.find(kNode2), std::string::npos) << f.why;
  }
  EXPECT_EQ(c.verdict(kCast2, node), WriterVerdict::expected);
  EXPECT_EQ(c.verdict(kCast2, bare), WriterVerdict::foreign);
  EXPECT_EQ(c.verdict(kCast2, other_node), WriterVerdict::foreign);
}

TEST(ForeignWriterClassifier, ARestartedNodesWritersAreExpectedBesideTheOldOnesStillMatched) {
  // A node killed with SIGKILL keeps its writer matched until its lease ends; the restarted
  // node is another participant, listed under the same node name.
  ForeignWriterClassifier c(1.0);
  c.watch(kCmd3, 3, kNode3, WatchedKind::cmd_vel);
  const Guid old_writer = guid(1, 3), new_writer = guid(5, 3);
  c.on_graph(participant(1), hosting(kNode3, {old_writer}));
  c.on_matched(kCmd3, old_writer, participant(1), 0.0);
  c.on_matched(kCmd3, new_writer, participant(5), 10.0);
  EXPECT_TRUE(c.accepts(kCmd3, old_writer));
  EXPECT_FALSE(c.accepts(kCmd3, new_writer));  // its graph not heard yet, the old one's is
  c.on_graph(participant(5), hosting(kNode3, {new_writer}));
  EXPECT_TRUE(c.accepts(kCmd3, new_writer));
  c.on_unmatched(kCmd3, old_writer);
  EXPECT_TRUE(c.update(20.0).empty());
  EXPECT_EQ(c.found(), 0u);
}

// --- plausibility ---------------------------------------------------------------------------

namespace {

rt::PlausibilityLimits limits(double v_max) {
  rt::PlausibilityLimits l;
  l.period_s = 0.1;
  l.stale_after_s = 0.3;
  l.max_speed_m_s = {HUGE_VAL, v_max, v_max};
  return l;
}

}  // namespace

TEST(BroadcastPlausibility, AnIndexMoreThanOneSampleAheadOfTheClockIsRefused) {
  rt::BroadcastPlausibility p(limits(HUGE_VAL));
  // The leader's go T0/2 ahead, as does sample 0 of every node: within one sample.
  EXPECT_EQ(p.check(0, 11, {0, 0, 0}, 1.05), rt::Plausibility::ok);
  EXPECT_EQ(p.check(1, 11, {0, 0, 0}, 1.0), rt::Plausibility::ok);  // exactly one sample ahead
  EXPECT_EQ(p.check(1, 12, {0, 0, 0}, 1.0), rt::Plausibility::ahead);
  EXPECT_EQ(p.check(1, 1000000, {0, 0, 0}, 1.0), rt::Plausibility::ahead);  // a forged index
  EXPECT_EQ(p.check(0, 0, {0, 0, 0}, -0.05), rt::Plausibility::ok);
}

TEST(BroadcastPlausibility, APoseFartherThanTheDriveCouldTakeItIsRefused) {
  rt::PlausibilityLimits l = limits(0.22);  // a TurtleBot3 Burger: 0.22 m/s straight
  rt::BroadcastPlausibility p(l);
  ASSERT_EQ(p.check(1, 10, {1.0, 2.0, 0}, 1.0), rt::Plausibility::ok);
  // One sample later (0.1 s, and two periods of estimate): 66 mm is reachable, 67 mm is not.
  EXPECT_EQ(p.check(1, 11, {1.066, 2.0, 0}, 1.1), rt::Plausibility::ok);
  EXPECT_EQ(p.check(1, 12, {1.066, 2.0661, 0}, 1.2), rt::Plausibility::jump);  // 66.1 mm > 66 mm
  // Refused: the reference stays robot 1's sample 11.
  EXPECT_EQ(p.check(1, 13, {1.066, 2.087, 0}, 1.3), rt::Plausibility::ok);  // 87 mm < 88 mm
  // A sender silent longer than stale_after starts afresh.
  EXPECT_EQ(p.check(1, 20, {50.0, 50.0, 0}, 2.0), rt::Plausibility::ok);
  // Another sender has its own reference; the leader (no drive) has no jump rule.
  EXPECT_EQ(p.check(2, 20, {-7.0, 0.0, 0}, 2.0), rt::Plausibility::ok);
  EXPECT_EQ(p.check(2, 21, {-6.9, 0.0, 0}, 2.1), rt::Plausibility::jump);  // 100 mm > 66 mm
  EXPECT_EQ(p.check(0, 20, {0, 0, 0}, 2.0), rt::Plausibility::ok);
  EXPECT_EQ(p.check(0, 21, {100, 0, 0}, 2.1), rt::Plausibility::ok);
  EXPECT_FALSE(l.jump_rule(0));
  EXPECT_TRUE(l.jump_rule(1));
}

TEST(BroadcastPlausibility, TheScenariosLimitsComeFromItsDrivesAndItsSensingNoise) {
  const cotrack::Scenario s = cotrack::load_scenario_file(
      std::string(COTRACK_SOURCE_DIR) + "/scenarios/turtlebot3.yaml", {"sensing.noise={x: 0.003, y: 0.004}"});
  const rt::PlausibilityLimits l = rt::PlausibilityLimits::of(s);
  EXPECT_DOUBLE_EQ(l.period_s, 0.1);
  EXPECT_DOUBLE_EQ(l.stale_after_s, 0.3);
  EXPECT_DOUBLE_EQ(l.noise_margin_m, 2 * rt::kNoiseSigmas * 0.005);
  ASSERT_EQ(l.max_speed_m_s.size(), 5u);
  EXPECT_FALSE(l.jump_rule(0));
  for (int i = 1; i <= 4; ++i) EXPECT_NEAR(l.max_speed_m_s[static_cast<std::size_t>(i)], 0.22, 1e-12);
  const cotrack::Scenario paper = cotrack::load_scenario_file(std::string(COTRACK_SOURCE_DIR) + "/scenarios/paper.yaml");
  for (int i = 0; i <= 4; ++i) EXPECT_FALSE(rt::PlausibilityLimits::of(paper).jump_rule(i));  // no drives
}

namespace {

/// The broadcasts of a simulated TurtleBot3 run (`cotrack run`'s exact closed loop, its drives
/// saturating) as the robots send them — their measured poses, with the scenario's sensing
/// noise drawn as the simulator draws it — checked as a receiver at t_k would: the refusals.
std::uint64_t refusals_in_a_noisy_run(double noise_m, double margin_sigmas) {
  cotrack::Scenario s = cotrack::load_scenario_file(
      std::string(COTRACK_SOURCE_DIR) + "/scenarios/turtlebot3.yaml",
      {"simulation.t_final=60", "simulation.output_period=0.1", "seed=7",
       "sensing.noise={x: " + std::to_string(noise_m) + ", y: " + std::to_string(noise_m) + "}"});
  rt::PlausibilityLimits l = rt::PlausibilityLimits::of(s);
  l.noise_margin_m *= margin_sigmas / rt::kNoiseSigmas;
  rt::BroadcastPlausibility p(l);
  std::uint64_t refused = 0;
  cotrack::simulate(s, [&](const cotrack::Sample& x) {
    const auto k = static_cast<std::int64_t>(std::llround(x.t / s.controller.period_s));
    for (int i = 1; i <= s.num_robots(); ++i) {
      const cotrack::Pose measured =
          cotrack::measured_pose(s.imperfections.noise, s.seed, i, k, x.shifted_poses[static_cast<std::size_t>(i)]);
      refused += p.check(i, k, measured, x.t) == rt::Plausibility::ok ? 0 : 1;
    }
  });
  return refused;
}

}  // namespace

TEST(BroadcastPlausibility, ALegitimateRunWithTheScenariosSensingNoiseIsNeverRefused) {
  // 600 samples of 4 saturating robots, σ = 3 cm on each axis: at 0.22 m/s a robot moves 22 mm
  // per sample, less than the noise moves a pose. With the margin (7σ on each of the two poses)
  // nothing is refused; without any margin the noise alone trips the rule, so the margin is
  // what keeps it quiet, not a loose bound.
  EXPECT_EQ(refusals_in_a_noisy_run(0.03, rt::kNoiseSigmas), 0u);
  EXPECT_GT(refusals_in_a_noisy_run(0.03, 0.0), 0u);
  EXPECT_EQ(refusals_in_a_noisy_run(0.0, rt::kNoiseSigmas), 0u);  // noise-free: the drive's bound alone
}
