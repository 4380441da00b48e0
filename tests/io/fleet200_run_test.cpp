// The run contract (sim/run.hpp) on scenarios/fleet200.yaml: both engines agree on two hundred
// robots. (The contract's own tests are tests/sim/run_test.cpp; this one reads its scenario file.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/run.hpp"
#include "support/run_records.hpp"

namespace cotrack {
namespace {

using testing::agreement_bound;
using testing::max_input_difference;
using testing::max_pose_difference;
using testing::run_with;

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
