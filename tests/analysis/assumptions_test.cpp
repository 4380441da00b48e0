// Tests of the measurements of Assumptions 1–2 (include/cotrack/analysis/assumptions.hpp).
#include "cotrack/analysis/assumptions.hpp"
#include "support/paper_scenario.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace cotrack::analysis {
namespace {

using cotrack::testing::paper_omega0;
using cotrack::testing::paper_omega0_dot;

// ∫ ω0² for the paper's leader: ω0² = 0.64 − 1.6 u^{−1/2} + u^{−1}, u = 400τ + 800.
double paper_window(double t, double T) {
  const auto G = [](double tau) {
    const double u = 400.0 * tau + 800.0;
    return 0.64 * tau - 1.6 * 2.0 * std::sqrt(u) / 400.0 + std::log(u) / 400.0;
  };
  return G(t + T) - G(t);
}

TEST(Assumptions, OmegaBarOfThePaperLeader) {
  const OmegaBarCheck r = omega_bar(paper_omega0, paper_omega0_dot, 100.0);
  EXPECT_TRUE(r.pass);
  // ω0 increases, ω̇0 decreases: sup|ω0| = ω0(100), sup|ω̇0| = ω̇0(0).
  EXPECT_DOUBLE_EQ(r.sup_omega0, paper_omega0(100.0));
  EXPECT_DOUBLE_EQ(r.t_sup_omega0, 100.0);
  EXPECT_DOUBLE_EQ(r.sup_omega0_dot, paper_omega0_dot(0.0));
  EXPECT_DOUBLE_EQ(r.t_sup_omega0_dot, 0.0);
  EXPECT_DOUBLE_EQ(r.value, paper_omega0(100.0));
  EXPECT_NE(r.note.find("omega_bar"), std::string::npos);
}

TEST(Assumptions, OmegaBarFindsInteriorMaxima) {
  // Peaks between samples: sparse grid, Brent must recover them.
  const auto w = [](double t) { return 0.3 * std::sin(1.3 * t + 0.2); };
  const auto wd = [](double t) { return 0.39 * std::cos(1.3 * t + 0.2); };
  SupOptions sparse;
  sparse.samples = 57;
  const OmegaBarCheck r = omega_bar(w, wd, 30.0, sparse);
  EXPECT_NEAR(r.sup_omega0, 0.3, 1e-14);
  EXPECT_NEAR(r.sup_omega0_dot, 0.39, 1e-14);
  EXPECT_NEAR(r.value, 0.39, 1e-14);
  EXPECT_NEAR(std::cos(1.3 * r.t_sup_omega0_dot + 0.2) * std::cos(1.3 * r.t_sup_omega0_dot + 0.2),
              1.0, 1e-12);
  EXPECT_TRUE(r.pass);
  // Non-finite values fail.
  const OmegaBarCheck bad = omega_bar([](double t) { return 1.0 / (t - 5.0); }, wd, 10.0,
                                      SupOptions{11, 4});
  EXPECT_FALSE(bad.pass);
  // ω0 ≡ 0 fails (ω̄ = 0).
  const OmegaBarCheck zero = omega_bar([](double) { return 0.0; }, [](double) { return 0.0; }, 10.0);
  EXPECT_FALSE(zero.pass);
}

TEST(Assumptions, PersistentExcitationOfThePaperLeader) {
  const double wb = paper_omega0(100.0);
  const double T = default_pe_window(wb);
  EXPECT_DOUBLE_EQ(T, 2.0 * std::numbers::pi / wb);
  const PECheck r = pe(paper_omega0, T, 100.0);
  EXPECT_TRUE(r.pass) << r.note;
  // ω0 > 0 increasing: the infimum is the first window.
  EXPECT_NEAR(r.value, paper_window(0.0, T), 1e-13 * r.value);
  EXPECT_DOUBLE_EQ(r.t_inf, 0.0);
  EXPECT_NEAR(pe_window_integral(paper_omega0, 42.0, T), paper_window(42.0, T), 1e-13);
}

TEST(Assumptions, PersistentExcitationOfASinusoid) {
  // ∫_t^{t+T} sin² = T/2 − cos(2t + T) sin(T)/2, minimum (T − |sin T|)/2 in the interior.
  const double T = 2.0;
  PEOptions sparse;
  sparse.samples = 41;
  const PECheck r = pe([](double t) { return std::sin(t); }, T, 20.0, sparse);
  EXPECT_TRUE(r.pass);
  EXPECT_NEAR(r.value, (T - std::abs(std::sin(T))) / 2.0, 1e-13);
  EXPECT_NEAR(std::cos(2 * r.t_inf + T), std::sin(T) > 0 ? 1.0 : -1.0, 1e-7);
  // No excitation.
  const PECheck none = pe([](double) { return 0.0; }, T, 20.0);
  EXPECT_FALSE(none.pass);
  // A gap longer than T: ω0 = 0 on [5, 9].
  const PECheck gap = pe([](double t) { return t > 5.0 && t < 9.0 ? 0.0 : 1.0; }, 3.0, 20.0);
  EXPECT_FALSE(gap.pass);
  // Window longer than the horizon.
  const PECheck too_long = pe([](double t) { return std::sin(t); }, 30.0, 20.0);
  EXPECT_FALSE(too_long.pass);
  EXPECT_THROW(pe([](double t) { return t; }, 0.0, 20.0), std::invalid_argument);
}

TEST(Assumptions, MFromSampledPositions) {
  const std::vector<std::array<double, 2>> p{{0.0, -6.25}, {3.0, -4.0}, {-6.5, 1.0}, {2.0, 2.0}};
  const MCheck r = M(p);
  EXPECT_TRUE(r.pass);
  EXPECT_EQ(r.value, 6.5);
  EXPECT_EQ(r.index, 2u);
  EXPECT_FALSE(M(std::vector<std::array<double, 2>>{}).pass);
  const std::vector<std::array<double, 2>> bad{{0.0, 1.0}, {std::numeric_limits<double>::infinity(), 0.0}};
  EXPECT_FALSE(M(bad).pass);
}

}  // namespace
}  // namespace cotrack::analysis
