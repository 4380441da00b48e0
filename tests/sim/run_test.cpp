// The run contract (sim/run.hpp): both engines through stream_run / simulate_run give the same
// schedule, world poses, the same outcome on a diverging run, and choose_engine's rule.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cotrack/error.hpp"
#include "cotrack/model/error_coordinates.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/sim/run.hpp"
#include "support/paper_scenario.hpp"
#include "support/run_records.hpp"

namespace cotrack {
namespace {

using testing::paper_scenario;

using testing::agreement_bound;
using testing::max_input_difference;
using testing::max_pose_difference;
using testing::run_with;

TEST(RunContract, EngineNamesRoundTrip) {
  for (Engine e : {Engine::automatic, Engine::general, Engine::fleet}) EXPECT_EQ(parse_engine(engine_name(e)), e);
  EXPECT_STREQ(engine_name(Engine::automatic), "auto");
  EXPECT_FALSE(parse_engine("automatic"));
  EXPECT_FALSE(parse_engine(""));
}

TEST(RunContract, BothEnginesGiveTheSameScheduleAndWorldPosesOnThePaperScenario) {
  const Scenario s = paper_scenario(Law::sampled);
  const RunRecord general = run_with(s, Engine::general);
  const RunRecord fleet = run_with(s, Engine::fleet);
  EXPECT_EQ(general.engine.engine, Engine::general);
  EXPECT_EQ(fleet.engine.engine, Engine::fleet);
  ASSERT_EQ(general.t.size(), 2501u);
  EXPECT_EQ(general.t, fleet.t);  // the same output times, bit for bit
  EXPECT_EQ(general.t.back(), 100.0);
  ASSERT_EQ(general.poses.size(), 2501u * 5);
  ASSERT_EQ(fleet.poses.size(), general.poses.size());
  EXPECT_FALSE(general.outcome.diverged);
  EXPECT_FALSE(fleet.outcome.diverged);
  // World poses: the fleet engine unshifts its own; robot 1 is near its place (offset −1, 0)
  // behind the leader, not on the leader.
  const Pose& leader = general.poses[2500 * 5], &one = general.poses[2500 * 5 + 1];
  EXPECT_NEAR(std::hypot(one.x - leader.x, one.y - leader.y), 1.0, 1e-4);  // final error ~1e-5
  const double d = max_pose_difference(general, fleet);
  std::printf("paper scenario, fleet vs general over 100 s: poses %.3g, inputs %.3g (bound %.3g)\n", d,
              max_input_difference(general, fleet), agreement_bound(s, general));
  EXPECT_GT(d, 0.0);  // two integrators, not one run twice
  EXPECT_LT(d, agreement_bound(s, general));
  EXPECT_LT(max_input_difference(general, fleet), agreement_bound(s, general));
  // The leader's commands at the samples are the same expressions at the same t.
  for (std::size_t j = 0; j < general.t.size(); ++j) {
    EXPECT_EQ(general.inputs[j * 5].v, fleet.inputs[j * 5].v);
    EXPECT_EQ(general.inputs[j * 5].omega, fleet.inputs[j * 5].omega);
  }
  // The ideal network's traffic, node by node.
  ASSERT_EQ(fleet.network.nodes.size(), general.network.nodes.size());
  for (std::size_t n = 0; n < general.network.nodes.size(); ++n) {
    const NodeTraffic &a = general.network.nodes[n], &b = fleet.network.nodes[n];
    EXPECT_EQ(a.sent, b.sent) << n;
    EXPECT_EQ(a.delivered, b.delivered) << n;
    EXPECT_EQ(a.samples, b.samples) << n;
    EXPECT_EQ(a.latched, b.latched) << n;
    EXPECT_EQ(a.broadcasts, b.broadcasts) << n;
  }
  EXPECT_EQ(general.network.total.sent, fleet.network.total.sent);
  EXPECT_EQ(general.network.total.samples, fleet.network.total.samples);
  EXPECT_EQ(general.network.total.latched, fleet.network.total.latched);
}

TEST(RunContract, TheGeneralEngineIsTheSimulatorBitForBit) {
  Scenario s = paper_scenario(Law::sampled);
  s.simulation.t_final_s = 10;
  std::vector<Pose> direct;
  simulate(s, [&](const Sample& x) { direct.insert(direct.end(), x.poses.begin(), x.poses.end()); });
  const RunRecord r = run_with(s, Engine::general);
  ASSERT_EQ(r.poses.size(), direct.size());
  for (std::size_t i = 0; i < direct.size(); ++i) {
    EXPECT_EQ(r.poses[i].x, direct[i].x);
    EXPECT_EQ(r.poses[i].y, direct[i].y);
    EXPECT_EQ(r.poses[i].theta, direct[i].theta);
  }
}

TEST(RunContract, TheFleetReportsOnlyTheSamplesThatAreOutputTimes) {
  Scenario s = paper_scenario(Law::naive_hold);
  s.simulation.t_final_s = 10;
  s.simulation.output_period_s = 0.16;  // 4 T0, 0.16 = 4·0.04 in doubles too
  const RunRecord general = run_with(s, Engine::general);
  const RunRecord fleet = run_with(s, Engine::fleet);
  ASSERT_EQ(general.t.size(), 63u);  // 0, 0.16, …, 9.92: t_final = 10 is not an output time
  EXPECT_EQ(general.t, fleet.t);
  EXPECT_LT(max_pose_difference(general, fleet), agreement_bound(s, general));
  // The general simulator does not latch at t_final when it writes no output there.
  EXPECT_EQ(general.network.total.samples, fleet.network.total.samples);
}

TEST(RunContract, OutputsAtSamplesIncludeAShortLastInterval) {
  Scenario s = paper_scenario(Law::sampled);
  s.simulation.t_final_s = 1.01;
  RunOptions o;
  o.outputs_at_samples = true;
  o.engine = Engine::general;
  const RunRecord general = simulate_run(s, o);
  o.engine = Engine::fleet;
  const RunRecord fleet = simulate_run(s, o);
  ASSERT_EQ(general.t.size(), 27u);  // t_k = k·0.04, k = 0..25, and t_final
  EXPECT_EQ(general.t, fleet.t);
  EXPECT_EQ(general.t.back(), 1.01);
  EXPECT_EQ(general.t[25], 25 * 0.04);
  EXPECT_LT(max_pose_difference(general, fleet), agreement_bound(s, general));
  s.controller.law = Law::continuous;
  EXPECT_THROW(simulate_run(s, o), std::invalid_argument);
}

TEST(RunContract, ADivergingRunIsAnOutcomeOfBothEnginesWithItsOutputsKept) {
  // T0 = 3 s, beyond the heading limit 1.84 s of the paper's graph (kω = 0.5): the headings
  // grow geometrically until the max formation error passes simulation.divergence_bound (1e6).
  Scenario s = paper_scenario(Law::sampled);
  s.controller.period_s = 3.0;
  s.simulation.output_period_s = 3.0;
  s.simulation.t_final_s = 600;
  RunOptions o;
  for (Engine e : {Engine::general, Engine::fleet}) {
    o.engine = e;
    const RunRecord r = simulate_run(s, o);
    SCOPED_TRACE(engine_name(e));
    EXPECT_EQ(r.engine.engine, e);
    ASSERT_TRUE(r.outcome.diverged);
    EXPECT_NE(r.outcome.message.find("exceeded"), std::string::npos) << r.outcome.message;
    ASSERT_FALSE(r.t.empty());
    EXPECT_GT(r.outcome.diverged_at_s, r.t.back());  // every output kept came before it
    EXPECT_LT(r.outcome.diverged_at_s, 600.0);
    EXPECT_EQ(r.poses.size(), r.t.size() * 5);
    // Every output kept is within the rule: E <= the bound (sim/divergence.hpp).
    for (std::size_t j = 0; j < r.t.size(); ++j) {
      std::vector<Pose> shifted(r.poses.begin() + static_cast<std::ptrdiff_t>(j * 5),
                                r.poses.begin() + static_cast<std::ptrdiff_t>(j * 5 + 5));
      double largest = 0;  // E, the max formation error (a NaN kept): analysis/run_metrics.hpp's
      for (std::size_t i = 1; i < 5; ++i) {
        const Pose follower = shift_by_offset(shifted[i], s.robots[i - 1].offset);
        const double norm = formation_error_norm(formation_error(follower, shifted[0]));
        if (!(norm <= largest)) largest = norm;
      }
      EXPECT_LE(largest, s.simulation.divergence_bound);
    }
    EXPECT_TRUE(r.network.nodes.empty());  // a diverged run reports no traffic (as before)
    std::printf("%s: diverged at t = %g s after %zu outputs: %s\n", engine_name(e), r.outcome.diverged_at_s,
                r.t.size(), r.outcome.message.c_str());
  }
  // Both stop on the same sampling interval: the fleet engine at its end, the general
  // simulator at the step inside it that passes the bound.
  o.engine = Engine::general;
  const RunRecord g = simulate_run(s, o);
  o.engine = Engine::fleet;
  const RunRecord f = simulate_run(s, o);
  EXPECT_EQ(g.t, f.t);
  EXPECT_LE(g.outcome.diverged_at_s, f.outcome.diverged_at_s);
  EXPECT_GT(g.outcome.diverged_at_s, f.outcome.diverged_at_s - s.controller.period_s);
}

TEST(RunContract, TheStepBudgetIsAnOutcomeToo) {
  Scenario s = paper_scenario(Law::sampled);
  s.simulation.t_final_s = 10;
  RunOptions o;
  o.max_steps = 100;
  for (Engine e : {Engine::general, Engine::fleet}) {
    o.engine = e;
    const RunRecord r = simulate_run(s, o);
    EXPECT_TRUE(r.outcome.diverged) << engine_name(e);
    EXPECT_NE(r.outcome.message.find("step budget"), std::string::npos) << r.outcome.message;
    EXPECT_LT(r.outcome.diverged_at_s, 10.0);
  }
}

TEST(RunContract, AProgressThatThrowsStopsEitherEngine) {
  struct Stop {};
  Scenario s = paper_scenario(Law::sampled);
  for (Engine e : {Engine::general, Engine::fleet}) {
    RunOptions o;
    o.engine = e;
    double seen = 0;
    o.progress = [&](double f) {
      seen = f;
      if (f > 0.1) throw Stop{};
    };
    EXPECT_THROW(stream_run(s, [](const Sample&) {}, o), Stop) << engine_name(e);
    EXPECT_GT(seen, 0.1);
    EXPECT_LT(seen, 0.2);
  }
}

/// The key choose_engine names when the fleet engine is asked for, or "(fleet)".
std::string refused_key(const Scenario& s) {
  try {
    const EngineChoice c = choose_engine(s, Engine::fleet);
    EXPECT_EQ(c.engine, Engine::fleet);
    EXPECT_EQ(c.why, "--engine fleet: asked for");
    EXPECT_EQ(choose_engine(s, Engine::automatic).why, kFleetTakenWhy);
    return "(fleet)";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, s.source);
    // auto takes the general simulator, saying why with the same key.
    const EngineChoice c = choose_engine(s, Engine::automatic);
    EXPECT_EQ(c.engine, Engine::general);
    EXPECT_EQ(c.why.rfind(e.where().key + ": ", 0), 0u) << c.why;
    return e.where().key;
  }
}

TEST(RunContract, ChooseEngineTakesTheFleetWhereItIsExact) {
  const Scenario paper = paper_scenario(Law::sampled);
  EXPECT_EQ(refused_key(paper), "(fleet)");
  EXPECT_EQ(choose_engine(paper, Engine::automatic).engine, Engine::fleet);
  EXPECT_EQ(choose_engine(paper, Engine::general).engine, Engine::general);
  EXPECT_EQ(refused_key(paper_scenario(Law::naive_hold)), "(fleet)");
  EXPECT_EQ(refused_key(paper_scenario(Law::continuous)), "controller.law");
  EXPECT_EQ(refused_key(paper_scenario(Law::kanayama)), "controller.law");
  EXPECT_EQ(refused_key(paper_scenario(Law::kanayama_sampled)), "controller.law");
  Scenario s = paper;
  s.controller.trigger.rule = TriggerRule::threshold;
  s.controller.trigger.c0 = 0.01;
  EXPECT_EQ(refused_key(s), "controller.trigger");
  s = paper;
  s.robots[2].drive = DriveSpec{0.1, 0.5, 20.0, Saturation::clip, ""};
  EXPECT_EQ(refused_key(s), "drive");
  s = paper;
  s.imperfections.network.compensation = Compensation::leader;
  EXPECT_EQ(refused_key(s), "network.compensation");
  s = paper;
  s.imperfections.clocks.robots = {{0.01, 0, 0}, {}, {}, {}};
  EXPECT_EQ(refused_key(s), "clocks");
  s = paper;
  s.imperfections.schedule.modes = {{0.0, s.graph.edges()}};
  EXPECT_EQ(refused_key(s), "graph.schedule");
  // The output schedule: every output time must be a sampling instant, bit for bit.
  s = paper;
  s.simulation.output_period_s = 0.05;
  EXPECT_EQ(refused_key(s), "simulation.output_period");
  s.simulation.output_period_s = 0.02;  // between the samples
  EXPECT_EQ(refused_key(s), "simulation.output_period");
  s.simulation.output_period_s = 0.08;
  EXPECT_EQ(refused_key(s), "(fleet)");
  s.simulation.t_final_s = 10.01;  // outputs up to 10, the last sample t_final is not one
  EXPECT_EQ(refused_key(s), "(fleet)");
  // Delay and loss: the fleet engine runs them exactly, but counts the traffic in total
  // only, so auto leaves them to the general simulator (per-node traffic in summary.json).
  s = paper;
  s.imperfections.network.delay_s = {0.01, 0.02};
  EXPECT_EQ(choose_engine(s, Engine::fleet).engine, Engine::fleet);
  const EngineChoice c = choose_engine(s, Engine::automatic);
  EXPECT_EQ(c.engine, Engine::general);
  EXPECT_EQ(c.why.rfind("network.delay: ", 0), 0u) << c.why;
  s = paper;
  s.imperfections.noise.sigma_x = 0.01;  // noise alone: the fleet, its traffic is the ideal one
  EXPECT_EQ(choose_engine(s, Engine::automatic).engine, Engine::fleet);
}

}  // namespace
}  // namespace cotrack

namespace cotrack {
namespace {

TEST(RunContract, TheFleetPathIsTheFleetEngineBitForBit) {
  Scenario s = testing::paper_scenario(Law::sampled);
  s.simulation.t_final_s = 10;
  RunOptions o;
  o.engine = Engine::fleet;
  const RunRecord r = simulate_run(s, o);
  FleetEngine engine = FleetEngine::from_scenario(s);
  std::vector<Pose> world;
  std::vector<Velocity> inputs;
  engine.run([&](const FleetEngine& e, std::size_t) {
    for (int n = 0; n <= 4; ++n) world.push_back(e.world_pose(n)), inputs.push_back(e.input(n));
  });
  ASSERT_EQ(r.poses.size(), world.size());
  // At t = 0 the contract reports the scenario's poses as given (the engine's world_pose
  // unshifts its shifted state there, one rounding: -0.33 + 1 - 1); from the first interval on,
  // the engine's own numbers.
  for (int n = 1; n <= 4; ++n) {
    EXPECT_EQ(r.poses[static_cast<std::size_t>(n)].x, s.robots[static_cast<std::size_t>(n - 1)].initial_pose.x);
    EXPECT_EQ(r.poses[static_cast<std::size_t>(n)].y, s.robots[static_cast<std::size_t>(n - 1)].initial_pose.y);
  }
  for (std::size_t i = 0; i < world.size(); ++i) {
    if (i >= 5 || i == 0) {
      EXPECT_EQ(r.poses[i].x, world[i].x);
      EXPECT_EQ(r.poses[i].y, world[i].y);
    }
    EXPECT_EQ(r.poses[i].theta, world[i].theta);
    EXPECT_EQ(r.inputs[i].v, inputs[i].v);
    EXPECT_EQ(r.inputs[i].omega, inputs[i].omega);
    EXPECT_EQ(r.commanded[i].v, inputs[i].v);
  }
}

}  // namespace
}  // namespace cotrack
