// The one divergence rule (sim/divergence.hpp): the rule itself, and both engines stopping
// by it — below the θ-limit too, where the old stop (a pose component over 1e6, armed only
// beyond the θ-limit) let a run end at E = 6.5e37 reported as converging.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cotrack/analysis/certificates.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/sim/divergence.hpp"
#include "cotrack/sim/run.hpp"

namespace cotrack {
namespace {

TEST(DivergenceRule, BreaksExactlyAboveTheBoundOnTheNormOfTheFormationError) {
  const DivergenceRule rule{5.0};
  const Pose leader{10.0, -2.0, 1.0};
  // e = (3, 4, 0): ‖e‖ = 5 exactly, on the bound: not broken.
  EXPECT_FALSE(rule.breaks({13.0, 2.0, 1.0}, leader));
  // Radians count with metres: the same position with a heading error of 0.5 is above it.
  EXPECT_TRUE(rule.breaks({13.0, 2.0, 1.5}, leader));
  // Far from the origin, in formation: the state is large, E is not.
  EXPECT_FALSE(rule.breaks({1e12 + 1, 1e12, 1.0}, {1e12, 1e12, 1.0}));
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  EXPECT_TRUE(rule.breaks({nan, 0.0, 0.0}, {0.0, 0.0, 0.0}));
  EXPECT_TRUE(rule.breaks({0.0, 0.0, 0.0}, {0.0, inf, 0.0}));  // a non-finite leader too
  EXPECT_TRUE(DivergenceRule{inf}.breaks({inf, 0.0, 0.0}, {0.0, 0.0, 0.0}));  // even with no bound
  const std::vector<Pose> fleet{{0, 0, 0}, {1, 0, 0}, {0, 7, 0}, {9, 0, 0}};
  EXPECT_EQ(rule.first_breaking(fleet), std::optional<std::size_t>(2));
  EXPECT_EQ(DivergenceRule{10.0}.first_breaking(fleet), std::nullopt);
  EXPECT_EQ(rule.message(2.5, fleet), "the max formation error 9 exceeded simulation.divergence_bound = 5 at t = 2.5 s");
}

Scenario hexagon(double period_s) {
  return load_scenario_file(std::string(COTRACK_SOURCE_DIR) + "/tests/cli/data/hexagon.yaml",
                            {"controller.period=" + std::to_string(period_s),
                             "simulation.output_period=" + std::to_string(period_s)});
}

TEST(DivergenceRule, BothEnginesStopTheHexagonBelowItsThetaLimit) {
  Scenario s = hexagon(1.6);
  const double limit = analysis::theta_limit(s.graph.H(), s.controller.gains.komega);
  ASSERT_GT(limit, 1.6);  // 1.62 s: the heading loop alone converges at this period
  ASSERT_EQ(s.simulation.divergence_bound, 1e6);
  double stopped[2] = {0, 0};
  for (Engine e : {Engine::general, Engine::fleet}) {
    SCOPED_TRACE(engine_name(e));
    RunOptions o;
    o.engine = e;
    const RunRecord r = simulate_run(s, o);
    ASSERT_TRUE(r.outcome.diverged);
    EXPECT_NE(r.outcome.message.find("exceeded simulation.divergence_bound = 1000000 at t = "), std::string::npos)
        << r.outcome.message;
    ASSERT_FALSE(r.t.empty());
    EXPECT_GT(r.outcome.diverged_at_s, r.t.back());
    EXPECT_LT(r.outcome.diverged_at_s, s.simulation.t_final_s);
    // Every output kept obeys the rule; the error had grown past the threshold long before.
    double last_e = 0;
    for (std::size_t j = 0; j < r.t.size(); ++j) {
      std::vector<Pose> shifted(r.poses.begin() + static_cast<std::ptrdiff_t>(j * 7),
                                r.poses.begin() + static_cast<std::ptrdiff_t>(j * 7 + 7));
      for (std::size_t i = 1; i < 7; ++i) shifted[i] = shift_by_offset(shifted[i], s.robots[i - 1].offset);
      last_e = max_formation_error(shifted);
      EXPECT_LE(last_e, 1e6);
    }
    EXPECT_GT(last_e, 1e3);
    stopped[e == Engine::fleet] = r.outcome.diverged_at_s;
  }
  // The general simulator stops at the step, the fleet engine at the sample after it.
  EXPECT_LE(stopped[0], stopped[1]);
  EXPECT_LE(stopped[1] - stopped[0], s.controller.period_s + 1e-9);

  // Without a bound the very same run goes on to the end, E astronomically large: the
  // bound, not the state, is what stops it.
  s.simulation.divergence_bound = std::numeric_limits<double>::infinity();
  RunOptions o;
  o.engine = Engine::fleet;
  double final_e = 0;
  const RunStream r = stream_run(s, [&](const Sample& x) { final_e = max_formation_error(x.shifted_poses); }, o);
  EXPECT_FALSE(r.outcome.diverged);
  EXPECT_GT(final_e, 1e30);
}

TEST(DivergenceRule, TheBoundIsTheScenariosOwn) {
  // The paper's run converges, but starts at E ≈ 8.5 (robot 4, 8.25 m off in y): with a
  // bound of 1 it diverges at t = 0 on both engines, with nothing observed.
  Scenario s = load_scenario_file(std::string(COTRACK_SOURCE_DIR) + "/scenarios/paper.yaml", {});
  s.simulation.t_final_s = 2.0;
  s.simulation.divergence_bound = 1.0;
  for (Engine e : {Engine::general, Engine::fleet}) {
    SCOPED_TRACE(engine_name(e));
    RunOptions o;
    o.engine = e;
    const RunRecord r = simulate_run(s, o);
    EXPECT_TRUE(r.outcome.diverged);
    EXPECT_EQ(r.outcome.diverged_at_s, 0.0);
    EXPECT_TRUE(r.t.empty());
  }
}

}  // namespace
}  // namespace cotrack
