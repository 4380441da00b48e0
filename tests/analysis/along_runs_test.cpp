// The paper's claims checked along simulated runs, and the sampling limits bracketed.

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "cotrack/analysis/lyapunov_monitor.hpp"
#include "cotrack/analysis/sampling_limit.hpp"
#include "cotrack/analysis/scenario_analysis.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack::analysis {
namespace {

using cotrack::testing::paper_scenario;

AnalyzeOptions without_bisection() {
  AnalyzeOptions o;
  o.empirical_limit = false;
  return o;
}

LyapunovChecks check_along_run(const Scenario& s) {
  const ScenarioAnalysis a = analyze_scenario(s, without_bisection());
  LyapunovMonitor monitor(s, a);
  simulate(s, [&](const Sample& x) { monitor.add(x); });
  return monitor.checks();
}

TEST(AlongRuns, OmegaNonIncreasingAndKExpBoundOnTwentyRandomInitialStates) {
  // Continuous law (CL-00): (der-omega) says Ω never increases; (eq-Kexp) bounds the norm.
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> pos(-0.05, 0.05), ang(-0.05, 0.05);
  double worst_omega = -HUGE_VAL, worst_kexp = -HUGE_VAL;
  for (int run = 0; run < 20; ++run) {
    Scenario s = paper_scenario(Law::continuous);
    s.simulation.t_final_s = 40.0;
    s.simulation.output_period_s = 0.1;
    // Small initial errors around the formation, so that M0(r0) is finite (it overflows
    // a double for r0 ≳ 7e-4 on this graph) and the K-exponential bound is not vacuous.
    for (RobotSpec& r : s.robots) {
      r.initial_pose = {s.leader.initial_pose().x + r.offset.px + pos(rng) * 1e-3,
                        s.leader.initial_pose().y + r.offset.py + pos(rng) * 1e-3,
                        s.leader.initial_pose().theta + ang(rng) * 1e-3};
    }
    const LyapunovChecks c = check_along_run(s);
    EXPECT_TRUE(c.omega_nonincreasing.applies);
    EXPECT_TRUE(c.kexp_bound.applies);
    EXPECT_GT(c.omega_nonincreasing.comparisons, 0u) << "run " << run;
    EXPECT_EQ(c.omega_nonincreasing.violations, 0u) << "run " << run;
    // M0(r0) is finite here, so every sample is a comparison.
    EXPECT_GT(c.kexp_bound.comparisons, 0u) << "run " << run;
    EXPECT_EQ(c.kexp_bound.not_compared, 0u) << "run " << run;
    EXPECT_EQ(c.kexp_bound.violations, 0u) << "run " << run;
    worst_omega = std::max(worst_omega, c.omega_nonincreasing.worst_margin);
    worst_kexp = std::max(worst_kexp, c.kexp_bound.worst_margin);
  }
  std::printf("20 runs: worst Ω increase margin %.3e, worst norm/bound − 1 = %.3e\n", worst_omega, worst_kexp);
  EXPECT_LT(worst_kexp, 0.0);  // the bound was finite and held with room
}

TEST(AlongRuns, OmegaNonIncreasingFromLargeInitialErrors) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-3, 3), ang(-3.14, 3.14);
  for (int run = 0; run < 20; ++run) {
    Scenario s = paper_scenario(Law::continuous);
    s.simulation.t_final_s = 30.0;
    s.simulation.output_period_s = 0.1;
    for (RobotSpec& r : s.robots) r.initial_pose = {pos(rng), pos(rng), ang(rng)};
    const LyapunovChecks c = check_along_run(s);
    EXPECT_GT(c.omega_nonincreasing.comparisons, 0u) << "run " << run;
    EXPECT_EQ(c.omega_nonincreasing.violations, 0u) << "run " << run;
    // From errors this large M0(r0) overflows a double: the K-exponential bound is infinite
    // and says nothing, so it is compared nowhere, and reported so (not as holding).
    EXPECT_EQ(c.kexp_bound.comparisons, 0u) << "run " << run;
    EXPECT_GT(c.kexp_bound.not_compared, 0u) << "run " << run;
    EXPECT_FALSE(c.kexp_bound.held()) << "run " << run;
  }
}

TEST(AlongRuns, ARisingOmegaIsCountedAsAViolation) {
  // The check can fail: two samples of the paper's fleet, in formation and then with robot 1
  // displaced, so Ω rises between them.
  const Scenario s = paper_scenario(Law::continuous);
  const ScenarioAnalysis a = analyze_scenario(s, without_bisection());
  LyapunovMonitor monitor(s, a);
  std::vector<Pose> shifted(s.robots.size() + 1, s.leader.initial_pose());
  monitor.add(Sample{0.0, {}, shifted, {}, {}});
  shifted[1].x += 0.5;
  shifted[1].theta += 0.3;
  monitor.add(Sample{0.1, {}, shifted, {}, {}});
  const ClaimCheck& c = monitor.checks().omega_nonincreasing;
  EXPECT_EQ(c.comparisons, 1u);
  EXPECT_EQ(c.violations, 1u);
  EXPECT_GT(c.worst_margin, 0.0);
  EXPECT_FALSE(c.held());
}

TEST(AlongRuns, SampledHeadingLyapunovContractsBySpRhoBelowT1Star) {
  Scenario s = paper_scenario(Law::sampled);
  s.controller.period_s = 0.02;  // < T1* ≈ 0.0297 on this graph
  s.simulation.t_final_s = 30.0;
  s.simulation.output_period_s = 0.02;
  const LyapunovChecks c = check_along_run(s);
  ASSERT_TRUE(c.v0_contraction.applies);
  EXPECT_LT(c.rho, 1.0);
  EXPECT_GT(c.v0_contraction.comparisons, 0u);
  EXPECT_EQ(c.v0_contraction.violations, 0u);
}

TEST(SamplingLimits, EmpiricalLimitIsBracketed) {
  const Scenario s = paper_scenario(Law::sampled);
  const ScenarioAnalysis a = analyze_scenario(s);
  ASSERT_TRUE(a.empirical.has_value());
  const double L = a.empirical->limit_s;
  std::printf("T* = %.4e s, θ-limit = %.4f s, empirical limit = %.4f s\n", a.sampling->T_star,
              *a.theta_limit, L);
  EXPECT_TRUE(try_period(s, 0.95 * L).converged);
  EXPECT_FALSE(try_period(s, 1.10 * L).converged);
  EXPECT_LE(L, *a.theta_limit);      // the headings alone already fail beyond the θ-limit
  EXPECT_GT(L, a.sampling->T_star);  // Theorem 3 is sufficient, so conservative
}

TEST(SamplingLimits, ThetaSubsystemOfTheSimulatorSwitchesAtTheThetaLimit) {
  // The simulated headings (not just the matrix recursion) converge at 0.99× and diverge at
  // 1.01× of the θ-limit: θ̄ of the last sample against the first.
  const Scenario base = paper_scenario(Law::sampled);
  const double limit = theta_limit(base.graph.H(), base.controller.gains.komega);
  auto final_over_initial = [&](double factor) {
    Scenario s = base;
    s.controller.period_s = factor * limit;
    s.simulation.t_final_s = 200 * s.controller.period_s;
    s.simulation.output_period_s = s.simulation.t_final_s;
    // The heading subsystem is what is measured here: at 1.01x the positions pass the default
    // divergence bound (E > 1e6) before the 200th sample, so the run is let go on.
    s.simulation.divergence_bound = HUGE_VAL;
    std::vector<double> norms;
    simulate(s, [&](const Sample& x) {
      double n = 0;
      for (std::size_t i = 1; i < x.shifted_poses.size(); ++i)
        n = std::max(n, std::abs(x.shifted_poses[i].theta - x.shifted_poses[0].theta));
      norms.push_back(n);
    });
    return norms.back() / norms.front();
  };
  EXPECT_LT(final_over_initial(0.99), 1.0);
  EXPECT_GT(final_over_initial(1.01), 1.0);
}

TEST(Analysis, FailedSpanningTreeIsReportedNotThrown) {
  Scenario s = paper_scenario(Law::sampled);
  s.graph = Digraph(4, {{0, 1, 1.0}, {1, 2, 1.0}, {3, 4, 1.0}, {4, 3, 1.0}});
  const ScenarioAnalysis a = analyze_scenario(s, without_bisection());
  EXPECT_FALSE(a.assumptions.spanning_tree);
  EXPECT_EQ(a.assumptions.unreachable, (std::vector<int>{3, 4}));
  EXPECT_FALSE(a.constants.has_value());
  ASSERT_FALSE(a.unavailable.empty());
  EXPECT_NE(a.unavailable.front().find("Assumption 3"), std::string::npos);
}

}  // namespace
}  // namespace cotrack::analysis
