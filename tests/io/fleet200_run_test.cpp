// The run contract (sim/run.hpp) on scenarios/fleet200.yaml: both engines agree on two hundred
// robots. (The contract's own tests are tests/sim/run_test.cpp; this one reads its scenario file.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/run.hpp"

namespace cotrack {
namespace {

RunRecord run_with(const Scenario& s, Engine e) {
  RunOptions o;
  o.engine = e;
  return simulate_run(s, o);
}

/// The largest difference of any pose component (x, y, θ) between two records of one schedule.
double max_pose_difference(const RunRecord& a, const RunRecord& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.poses.size(); ++i)
    d = std::max({d, std::abs(a.poses[i].x - b.poses[i].x), std::abs(a.poses[i].y - b.poses[i].y),
                  std::abs(a.poses[i].theta - b.poses[i].theta)});
  return d;
}

double max_input_difference(const RunRecord& a, const RunRecord& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.inputs.size(); ++i)
    d = std::max({d, std::abs(a.inputs[i].v - b.inputs[i].v), std::abs(a.inputs[i].omega - b.inputs[i].omega)});
  return d;
}

/// The agreement the two engines can have on a run: the general simulator's error control
/// admits an error of abs + rel·|x| per step, at least one step per sampling interval, and
/// the fleet engine is at rounding level (docs/performance.md), so after K intervals the
/// two differ by at most about K·(abs + rel·max|x|) — if the errors added up, which on a
/// converging loop they do not.
double agreement_bound(const Scenario& s, const RunRecord& r) {
  double largest = 0;
  for (const Pose& p : r.poses) largest = std::max({largest, std::abs(p.x), std::abs(p.y), std::abs(p.theta)});
  const double intervals = std::ceil(s.simulation.t_final_s / s.controller.period_s);
  return intervals * (s.simulation.abs_tolerance + s.simulation.rel_tolerance * largest);
}

TEST(RunContract, TwoHundredRobotsAgreeBetweenTheEngines) {
  Scenario s = load_scenario_file(std::string(COTRACK_SOURCE_DIR) + "/scenarios/fleet200.yaml",
                                  {"simulation.t_final=20"});
  EXPECT_EQ(choose_engine(s, Engine::automatic).engine, Engine::fleet);
  const RunRecord general = run_with(s, Engine::general);
  const RunRecord fleet = run_with(s, Engine::fleet);
  ASSERT_EQ(general.t.size(), 63u);
  EXPECT_EQ(general.t, fleet.t);
  EXPECT_EQ(fleet.nodes, 201);
  const double d = max_pose_difference(general, fleet);
  std::printf("fleet200, fleet vs general over 20 s: poses %.3g, inputs %.3g (bound %.3g), max turn %.3g rad\n", d,
              max_input_difference(general, fleet), agreement_bound(s, general), fleet.fleet_max_turn_rad);
  EXPECT_LT(fleet.fleet_max_turn_rad, 0.5);  // where the quadrature is at rounding level
  EXPECT_LT(d, agreement_bound(s, general));
  EXPECT_LT(max_input_difference(general, fleet), agreement_bound(s, general));
}

}  // namespace
}  // namespace cotrack
