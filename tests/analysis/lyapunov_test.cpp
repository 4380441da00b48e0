// Tests of the Lyapunov functions (include/cotrack/analysis/lyapunov.hpp).
#include "cotrack/analysis/lyapunov.hpp"
#include "support/paper_scenario.hpp"

#include <gtest/gtest.h>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <cmath>
#include <random>
#include <stdexcept>

namespace cotrack::analysis {
namespace {

using cotrack::testing::paper_omega0;

TEST(Lyapunov, W3ClosedFormEqualsQuadrature) {
  for (double W2v : {1e-9, 1e-6, 1e-3, 0.1, 0.3, 0.4999, 0.5, 0.5001, 1.0, 2.5, 7.0, 30.0, 200.0}) {
    double err = 0.0;
    const double quad = boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
        [](double s) { return (std::exp(s) - 1.0) / std::exp(s); }, 0.0, W2v, 10, 1e-14, &err);
    // For tiny W2 the integrand 1 − e^{−s} loses digits; use −expm1(−s) there as reference
    // too and accept the better of the two.
    const double quad2 = boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
        [](double s) { return -std::expm1(-s); }, 0.0, W2v, 10, 1e-14, &err);
    const double w3 = W3(W2v);
    EXPECT_NEAR(w3, quad2, 1e-14 * quad2) << "W2 = " << W2v;
    EXPECT_NEAR(w3, quad, 1e-9 * quad + 1e-18) << "W2 = " << W2v;
    // Identity W3 = W2 − 1 + e^{−W2}, evaluated naively where it is accurate.
    if (W2v >= 0.1) {
      EXPECT_NEAR(w3, W2v - 1.0 + std::exp(-W2v), 1e-13 * w3);
    }
  }
  // Continuity across the series / expm1 switch at 1/2.
  EXPECT_NEAR(W3(std::nextafter(0.5, 0.0)), W3(0.5), 1e-15);
  EXPECT_EQ(W3(0.0), 0.0);
}

TEST(Lyapunov, W3OfW1IsLogMinusRatio) {
  for (double w1 : {1e-8, 1e-3, 0.5, 1.0, 7.0, 1e3, 1e8}) {
    const double expected = std::log1p(w1) - w1 / (1.0 + w1);
    const double tol = w1 < 1e-2 ? 1e-6 * expected : 1e-13 * expected;  // naive form cancels
    EXPECT_NEAR(W3_of_W1(w1), expected, tol) << w1;
  }
  // Small W1: W3 ≈ W1²/2 − 2W1³/3 (series of ln(1+W) − W/(1+W)).
  const double w = 1e-6;
  EXPECT_NEAR(W3_of_W1(w), w * w / 2 - 2 * w * w * w / 3, 1e-12 * w * w);
  // The two inequalities used in Theorem 2's proof (Remark after it): (1/2, 1/128, 7).
  for (double w1 = 1e-3; w1 <= 7.0; w1 += 1e-3) EXPECT_LE(w1 * w1 / 128.0, W3_of_W1(w1));
  for (double w1 = 7.0; w1 <= 1e6; w1 *= 1.01) EXPECT_LE(0.5 * std::log1p(w1), W3_of_W1(w1));
}

TEST(Lyapunov, PhiSingleIntegralEqualsDoubleIntegral) {
  const auto w = [](double t) { return 0.3 + 0.5 * std::sin(1.7 * t); };
  const double T = 3.0;
  for (double t : {3.0, 4.2, 10.0}) {
    // (2/T) ∫_{t−T}^{t} ∫_s^t ω0² dτ ds by nested Gauss–Kronrod.
    double err = 0.0;
    const double inner_outer = boost::math::quadrature::gauss_kronrod<double, 31>::integrate(
        [&](double s) {
          double e2 = 0.0;
          return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(
              [&](double tau) { return w(tau) * w(tau); }, s, t, 8, 1e-14, &e2);
        },
        t - T, t, 8, 1e-14, &err);
    EXPECT_NEAR(phi(t, T, w), 1.0 + 2.0 / T * inner_outer, 1e-13);
  }
  // Constant ω0 = c: φ = 1 + c² T.
  EXPECT_NEAR(phi(5.0, 2.0, [](double) { return 0.7; }), 1.0 + 0.49 * 2.0, 1e-14);
  // Bounds 1 ≤ φ ≤ 1 + Tω̄² (≤ 1 + Tω̄ since ω̄ ≤ 1 here).
  for (double t = 0.0; t < 20.0; t += 0.37) {
    const double p = phi(t + 3.0, T, w);
    EXPECT_GE(p, 1.0);
    EXPECT_LE(p, 1.0 + T * 0.8 * 0.8 + 1e-14);
  }
}

TEST(Lyapunov, PhiBeforeTheStart) {
  // Paper leader: ω0 is real only for t > −2, so φ(t) needs t − T > −2 with as_given.
  const double T = 7.9;
  EXPECT_THROW(phi(0.0, T, paper_omega0), std::domain_error);
  EXPECT_NO_THROW(phi(T - 1.0, T, paper_omega0));
  PhiOptions hold;
  hold.pre_history = PhiOptions::PreHistory::hold_initial;
  const double w0 = paper_omega0(0.0);
  // t = 0: the whole window is held: φ = 1 + (2/T) w0² T²/2 = 1 + w0² T.
  EXPECT_NEAR(phi(0.0, T, paper_omega0, hold), 1.0 + w0 * w0 * T, 1e-14);
  // t ≥ T: the option makes no difference.
  EXPECT_NEAR(phi(T + 1.0, T, paper_omega0, hold), phi(T + 1.0, T, paper_omega0), 1e-15);
  // Mixed window, against a direct quadrature of the held signal.
  const double t = 3.0;
  double err = 0.0;
  const double I = boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
                       [&](double tau) {
                         const double v = tau < 0 ? w0 : paper_omega0(tau);
                         return (tau - t + T) * v * v;
                       },
                       t - T, 0.0, 10, 1e-14, &err) +
                   boost::math::quadrature::gauss_kronrod<double, 61>::integrate(
                       [&](double tau) {
                         const double v = paper_omega0(tau);
                         return (tau - t + T) * v * v;
                       },
                       0.0, t, 10, 1e-14, &err);
  EXPECT_NEAR(phi(t, T, paper_omega0, hold), 1.0 + 2.0 / T * I, 1e-13);
}

TEST(Lyapunov, FunctionsAndTheSandwichOfClaim1) {
  Eigen::MatrixXd D = Eigen::Vector3d(4.0 / 3.0, 1.0, 0.75).asDiagonal();
  Eigen::VectorXd x(3), y(3), th(3);
  x << 1.0, -2.0, 0.5;
  y << 0.0, 1.0, 2.0;
  th << 0.1, 0.2, -0.3;
  EXPECT_NEAR(V0(th, D), 0.5 * (4.0 / 3.0 * 0.01 + 0.04 + 0.75 * 0.09), 1e-15);
  EXPECT_NEAR(V1(x, y, D), 0.5 * (4.0 / 3.0 + 4.0 + 0.75 * 0.25 + 1.0 + 0.75 * 4.0), 1e-14);
  const double v1 = V1(x, y, D), xDy = -2.0 + 0.75;
  EXPECT_NEAR(W1(1.5, 2.0, 0.3, x, y, D), 3.5 * v1 - 0.3 * xDy, 1e-14);
  EXPECT_NEAR(W2(1.0), std::log(2.0), 1e-16);
  EXPECT_EQ(Omega(0.25, 3.0, 0.5), 1.75);
  EXPECT_THROW(V0(Eigen::VectorXd::Ones(2), D), std::invalid_argument);

  // (ieq-w1): V1 ≤ W1 ≤ (1 + Tω̄ + 2γ) V1 for γ ≥ ω̄ (ω̄ ≤ 1 so φ ≤ 1 + Tω̄ holds).
  const auto w = [](double t) { return 0.3 + 0.5 * std::sin(1.7 * t); };
  const double T = 3.0, wb = 0.85, gamma = wb;
  LyapunovParameters p{D, gamma, 2.0, T, {}};
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  for (int k = 0; k < 200; ++k) {
    for (int i = 0; i < 3; ++i) {
      x(i) = n01(rng);
      y(i) = n01(rng);
      th(i) = n01(rng);
    }
    const double t = 3.0 + 0.1 * k;
    const LyapunovValues v = lyapunov_values(t, x, y, th, p, w);
    EXPECT_GE(v.W1, v.V1 * (1 - 1e-14));
    EXPECT_LE(v.W1, (1.0 + T * wb + 2 * gamma) * v.V1);
    EXPECT_NEAR(v.W2, std::log1p(v.W1), 1e-15 * v.W2);
    EXPECT_NEAR(v.W3, std::log1p(v.W1) - v.W1 / (1 + v.W1), 1e-12 * v.W3);
    EXPECT_NEAR(v.Omega, v.W3 + 2.0 * v.V0, 1e-15 * v.Omega);
    EXPECT_EQ(v.omega0, w(t));
  }
}

}  // namespace
}  // namespace cotrack::analysis
