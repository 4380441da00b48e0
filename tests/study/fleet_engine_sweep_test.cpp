// A sweep over the fleet engine's imperfections (study/sweep.hpp): each run its own draws, the
// seed the sweep gives a run is the general simulator's same run, and what the engine refuses
// (asynchronous clocks) runs on the general simulator inside the sweep. (The engine's own
// tests are tests/sim/fleet_engine_network_test.cpp.)

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/study/sweep.hpp"
#include "support/engine_runs.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack {
namespace {

using testing::core_run;
using testing::CoreRun;
using testing::EngineRun;
using testing::engine_run;
using testing::max_deviation;
using testing::paper_scenario;

TEST(FleetEngineNetwork, SweepRunsDrawTheirOwnImperfectionsAndRefusedKeysGoToTheGeneralSimulator) {
  auto sweep_of = [](const Imperfections& imp) {
    SweepSpec spec;
    spec.load = [imp](const std::vector<std::string>&) {
      Scenario s = paper_scenario(Law::sampled);
      s.simulation.t_final_s = 4.0;
      s.imperfections = imp;
      return s;
    };
    spec.runs = 3;
    spec.seed = 1;
    return Sweep(spec);
  };
  Imperfections lossy;
  lossy.network.loss_model = LossModel::bernoulli;
  lossy.network.loss_probability = 0.3;
  lossy.noise = {1e-3, 1e-3, 1e-3};
  const Sweep engine = sweep_of(lossy);
  const SweepRunResult r0 = engine.run_one(0), r1 = engine.run_one(1);
  EXPECT_NE(r0.final_error, r1.final_error);  // a Monte-Carlo study: each run its own draws
  EXPECT_EQ(r0.final_error, engine.run_one(0).final_error);
  // Run 0 on the general simulator, with the seed the sweep gives run 0's draws: the same run.
  Scenario s = paper_scenario(Law::sampled);
  s.simulation.t_final_s = 4.0;
  s.imperfections = lossy;
  s.seed = derive_seed(r0.seed, 2);
  const CoreRun core = core_run(s);
  const EngineRun direct = engine_run(s);
  EXPECT_LT(max_deviation(core.final, direct.final), 1e-10);
  // Asynchronous clocks: refused by the engine, run by simulate() in the sweep.
  Imperfections clocks;
  clocks.clocks.robots = {{0.01, 0, 0}, {0.02, 0, 0}, {}, {}};
  const SweepRunResult c = sweep_of(clocks).run_one(0);
  EXPECT_FALSE(c.diverged);
  EXPECT_TRUE(std::isfinite(c.final_error));
}

}  // namespace
}  // namespace cotrack
