// Assumption 2 judged as the paper states it (windows [t, t + T] with t >= 0), the extension
// of ω0 before t = 0 that φ of Claim 1 needs (the first window played once before the start),
// and a leader that does not turn (ω0 = 0: PE fails, μ = 0, the graph results remain).

#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <numbers>

#include "cotrack/analysis/lyapunov.hpp"
#include "cotrack/analysis/scenario_analysis.hpp"
#include "support/paper_scenario.hpp"

namespace cotrack::analysis {
namespace {

constexpr double pi = std::numbers::pi;

TEST(PEJudgement, SineIsPersistentlyExcitingWithMuPi) {
  // ω̄ = max(sup|sin|, sup|cos|) = 1, so T = 2π/ω̄ = 2π and ∫_t^{t+2π} sin² = π for every t.
  const Scenario s = cotrack::testing::paper_scenario(Law::sampled, cotrack::testing::kPaperV0, "sin(t)");
  const Assumption2 a = assumption2(s);
  // sup|ω̇0| comes from muparser's numerical derivative, good to about 1e-9.
  EXPECT_NEAR(a.omega_bar.value, 1.0, 1e-8);
  const double T = a.pe.T;
  EXPECT_NEAR(T, 2 * pi / a.omega_bar.value, 1e-15);
  // ∫_t^{t+T} sin² = T/2 − (sin(2t + 2T) − sin 2t)/4, whose infimum over t is T/2 − |sin T|/2:
  // π for T = 2π, and that exactly for the T measured.
  EXPECT_NEAR(a.pe.value, T / 2 - std::abs(std::sin(T)) / 2, 1e-12);
  EXPECT_NEAR(a.pe.value, pi, 1e-7);
  EXPECT_TRUE(a.pe.pass);
  const ScenarioAnalysis full = analyze_scenario(s, [] {
    AnalyzeOptions o;
    o.empirical_limit = false;
    return o;
  }());
  EXPECT_TRUE(full.constants.has_value());  // so the certificates exist for sin(t)
}

TEST(PEJudgement, PaperLeaderMuIsTheFirstWindowInClosedForm) {
  // ω0 = 0.8 − (400t + 800)^(−1/2) increases, so the weakest window is the first, [0, T]:
  // ∫_0^T ω0² = 0.64 T − 0.008 (√(400T + 800) − √800) + ln((400T + 800)/800)/400.
  const Scenario s = cotrack::testing::paper_scenario(Law::sampled);
  const Assumption2 a = assumption2(s);
  const double T = a.pe.T;
  const double mu = 0.64 * T - 0.008 * (std::sqrt(400 * T + 800) - std::sqrt(800.0)) +
                    std::log((400 * T + 800) / 800) / 400;
  EXPECT_NEAR(a.pe.value, mu, 1e-10 * mu);
  EXPECT_NEAR(a.pe.t_inf, 0.0, 1e-6);
  EXPECT_TRUE(a.pe.pass);
}

TEST(PEJudgement, FirstWindowExtensionKeepsMuInPhi) {
  // With ω0(τ) = ω0(τ + T) on [−T, 0), φ̇(t) = 2ω0²(t) − (2/T)∫_{t−T}^{t}ω0² and the window
  // integral equals ∫_0^T ω0² for t ∈ [0, T]: check φ̇ by a central difference.
  const auto w = [](double t) { return std::sin(t); };
  const double T = 2 * pi;
  PhiOptions first;
  first.pre_history = PhiOptions::PreHistory::repeat_first_window;
  // φ(0) = 1 + (2/T)∫_0^T u sin²u du = 1 + (2/T)π² = 1 + π.
  EXPECT_NEAR(phi(0.0, T, w, first), 1.0 + pi, 1e-12);
  for (double t : {0.4, 1.3, 3.0, 5.9}) {
    const double h = 1e-5;
    const double derivative = (phi(t + h, T, w, first) - phi(t - h, T, w, first)) / (2 * h);
    EXPECT_NEAR(derivative, 2 * std::sin(t) * std::sin(t) - (2 / T) * pi, 1e-7) << "t = " << t;
  }
  // Held at ω0(0) = 0 instead, the window [−T, 0] carries nothing: φ(0) = 1.
  PhiOptions hold;
  hold.pre_history = PhiOptions::PreHistory::hold_initial;
  EXPECT_NEAR(phi(0.0, T, w, hold), 1.0, 1e-15);
  // From t = T on, the extension no longer matters.
  EXPECT_NEAR(phi(T + 0.5, T, w, first), phi(T + 0.5, T, w), 1e-13);
  EXPECT_THROW(phi(-0.1, T, w, first), std::invalid_argument);
}

TEST(PEJudgement, PaperLeaderPhiOnTheFirstWindowAgainstDirectQuadrature) {
  const Scenario s = cotrack::testing::paper_scenario(Law::sampled);
  const auto w = [&](double t) { return s.leader.omega0(t); };
  const double T = 7.9;
  PhiOptions first;
  first.pre_history = PhiOptions::PreHistory::repeat_first_window;
  const double t = 3.0;
  double err = 0;
  using GK = boost::math::quadrature::gauss_kronrod<double, 61>;
  // ∫_{t−T}^{t} (τ − t + T) ω̃0(τ)² dτ with ω̃0(τ) = ω0(τ + T) for τ < 0.
  const double I =
      GK::integrate([&](double tau) { return (tau - t + T) * w(tau + T) * w(tau + T); }, t - T, 0.0, 10, 1e-14, &err) +
      GK::integrate([&](double tau) { return (tau - t + T) * w(tau) * w(tau); }, 0.0, t, 10, 1e-14, &err);
  EXPECT_NEAR(phi(t, T, w, first), 1 + 2 / T * I, 1e-12);
}

TEST(PEJudgement, ALeaderThatDoesNotTurnFailsPEAndKeepsTheGraphResults) {
  const Scenario s = cotrack::testing::paper_scenario(Law::sampled, cotrack::testing::kPaperV0, "0");
  AnalyzeOptions o;
  o.empirical_limit = false;
  const ScenarioAnalysis a = analyze_scenario(s, o);
  EXPECT_FALSE(a.assumptions.pe.pass);
  EXPECT_EQ(a.assumptions.pe.value, 0.0);
  EXPECT_TRUE(std::isnan(a.assumptions.pe.T));
  EXPECT_FALSE(a.assumptions.omega_bar.pass);
  EXPECT_NE(a.assumptions.pe.note.find("need not converge"), std::string::npos);
  ASSERT_TRUE(a.graph && a.theta_limit && a.T1_star);
  EXPECT_FALSE(a.constants || a.sampling || a.kexp);
  // The same T1* = h1/h2 as when every assumption holds (it needs only the graph and kω).
  const ScenarioAnalysis paper = analyze_scenario(cotrack::testing::paper_scenario(Law::sampled), o);
  ASSERT_TRUE(paper.sampling);
  EXPECT_NEAR(*a.T1_star, paper.sampling->T1_star, 1e-15 * paper.sampling->T1_star);
  EXPECT_NEAR(*a.theta_limit, *paper.theta_limit, 0.0);
}

}  // namespace
}  // namespace cotrack::analysis
