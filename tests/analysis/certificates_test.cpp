// Tests of the certificate constants (include/cotrack/analysis/certificates.hpp).
#include "cotrack/analysis/certificates.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "cotrack/graph/digraph.hpp"

namespace cotrack::analysis {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::MatrixXd paper_H() {
  // The graph cotrack uses for the paper's example (its Fig. 1 is not in the text).
  return Digraph(4, {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 1, 1.0}, {1, 3, 1.0}})
      .H();
}

// Paper-like leader numbers (exact values do not matter for the structural tests).
CertificateInputs paper_like_inputs() {
  CertificateInputs in;
  in.H = paper_H();
  in.kv = 1.0;
  in.komega = 0.5;
  in.M = 7.0;
  in.omega_bar = 0.8 - 1.0 / std::sqrt(40800.0);
  in.T = 2.0 * M_PI / in.omega_bar;
  in.mu = 4.78;
  in.T0 = 0.04;
  return in;
}

void expect_rel(double actual, double expected, double tol, const char* what) {
  EXPECT_LE(std::abs(actual - expected), tol * std::abs(expected))
      << what << ": actual " << actual << " expected " << expected;
}

// ---------------------------------------------------------------------------------------
// One follower pinned to the leader, H = [a]: everything in closed form.
//   η = ξ = 1/a, D = [1], Q = [2a], λmin(Q) = 2a, λ(D) = 1, ‖H‖ = ‖DH‖ = a.
TEST(Certificates, OneFollowerClosedForm) {
  const double a = 2.0, kv = 1.5, kw = 0.7, M = 3.0, wb = 0.6, T = 5.0, mu = 1.2, T0 = 0.01;
  CertificateInputs in{Eigen::MatrixXd::Constant(1, 1, a), kv, kw, M, wb, T, mu, T0};
  const GraphCertificate g = graph_certificate(in.H);
  EXPECT_DOUBLE_EQ(g.D(0, 0), 1.0);
  EXPECT_DOUBLE_EQ(g.Q(0, 0), 2.0 * a);
  EXPECT_DOUBLE_EQ(g.lambda_min_Q, 2.0 * a);
  EXPECT_DOUBLE_EQ(g.lambda_min_D, 1.0);
  EXPECT_DOUBLE_EQ(g.lambda_max_D, 1.0);
  EXPECT_DOUBLE_EQ(g.norm_H, a);
  EXPECT_DOUBLE_EQ(g.norm_DH, a);
  EXPECT_DOUBLE_EQ(g.eigenvalues_H(0).real(), a);

  const Constants c = certificate_constants(in, g);
  const double tol = 1e-14;
  // ε = (T/μ) ω̄ (1 + k_v)
  const double eps = T / mu * wb * (1.0 + kv);
  expect_rel(c.epsilon, eps, tol, "epsilon");
  // γ = max{(1/(k_v a)) [k_v ε ω̄ a²/2 + ε ω̄/2 + 2ω̄²] − 1, ω̄}
  const double gamma = std::max((kv * eps * wb * a * a / 2 + eps * wb / 2 + 2 * wb * wb) / (kv * a) - 1,
                                wb);
  expect_rel(c.gamma, gamma, tol, "gamma");
  EXPECT_NEAR(c.gamma, 3.615, 1e-12);  // by hand: (11.25 + 1.875 + 0.72)/3 − 1
  const double g1 = 1 + gamma + T * wb + wb;
  const double C1 = 2 * kw * wb * a, C2 = 2 * std::sqrt(2.0) * kw * M * g1 * a;
  expect_rel(c.C1, C1, tol, "C1");
  expect_rel(c.C2, C2, tol, "C2");
  const double C0 = (C1 + std::sqrt(C1 * C1 + C2 * C2)) / 2;
  expect_rel(c.C0, C0, tol, "C0");
  const double s = (C1 + std::sqrt(C1 * C1 + C2 * C2)) / C2;
  expect_rel(c.W_at_C0, s * s, tol, "W_at_C0");
  const double C0bar = mu / (T * (1 + T * wb + 2 * gamma));
  expect_rel(c.C0bar, C0bar, tol, "C0bar");
  expect_rel(c.sigma, C0 * C0 / (a * kw * C0bar), tol, "sigma");  // 2C0²/(2a k_ω C̄0)
  expect_rel(c.C3, std::min(C0bar / 4, kw * a / 2), tol, "C3");
  expect_rel(c.h1, 2 * a * kw, tol, "h1");
  expect_rel(c.h2, 2 * kw * kw * a * a, tol, "h2");
  const double C4 = 2 * kv * g1 * a;
  expect_rel(c.C4, C4, tol, "C4");
  expect_rel(c.L1, kv * a, tol, "L1");
  expect_rel(c.L2, 2 * kw * M * a, tol, "L2");
  // L3 = √2 (k_v a + k_ω C̄0 a/(4·2k_ω ω̄ a) + ω̄) = √2 (k_v a + C̄0/(8ω̄) + ω̄)
  const double L3 = std::sqrt(2.0) * (kv * a + C0bar / (8 * wb) + wb);
  expect_rel(c.L3, L3, tol, "L3");
  const double C5 = std::sqrt(2.0) * kw * M * a;
  expect_rel(c.C5, C5, tol, "C5");
  EXPECT_TRUE(c.phi_bound_holds);

  const SamplingBounds b = sampling_bounds(in, g, c);
  expect_rel(b.T1_star, 1.0 / (kw * a), tol, "T1*");          // h1/h2
  expect_rel(b.theta_limit, 2.0 / (kw * a), tol, "theta");    // |1 − k_ω T0 a| < 1
  expect_rel(b.T2_star_a, 3 * C0bar / (4 * C2), tol, "T2*a");
  // T2*_b: the positive root of C4C5 T² + (C2 + C4L3) T − 3C̄0/4, by the paper's formula in
  // long double (cancellation costs ~6 digits of the 18).
  const long double A = static_cast<long double>(C4) * C5, B = static_cast<long double>(C2) + static_cast<long double>(C4) * L3;
  const long double root = (-B + std::sqrt(B * B + 3.0L * C0bar * C4 * C5)) / (2.0L * A);
  expect_rel(b.T2_star_b, static_cast<double>(root), 1e-9, "T2*b");
  expect_rel(b.T2_star, std::min(b.T2_star_a, b.T2_star_b), 0, "T2*");
  expect_rel(b.T_star, std::min({1.0 / (kw * a), b.T2_star_a, b.T2_star_b}), tol, "T*");
  const double q = T0 * kw * a;  // h2 T0/h1
  expect_rel(b.rho, std::exp(-kw * a * T0) * (1 - q) + q, tol, "rho");
  EXPECT_TRUE(std::isnan(b.chi));  // T0 = 0.01 ≫ T2*
  EXPECT_FALSE(b.T0_admissible);
  const double C6 = C4 * C5 * T0 * T0 + (C4 * L3 + C2) * T0;
  expect_rel(b.C6, C6, tol, "C6");

  // χ where it is defined: T0 = T2*/2.
  CertificateInputs in2 = in;
  in2.T0 = b.T2_star / 2;
  const SamplingBounds b2 = sampling_bounds(in2, g, c);
  const double C6b = C4 * C5 * in2.T0 * in2.T0 + (C4 * L3 + C2) * in2.T0;
  const double p = 4 * C6b / (3 * C0bar);
  expect_rel(b2.chi, std::exp(-3 * C0bar * in2.T0 / 8) * (1 - p) + p, 1e-13, "chi");
  EXPECT_LT(b2.chi, 1.0);
  EXPECT_GT(b2.chi, 0.0);
  EXPECT_TRUE(b2.T0_admissible);

  // M0(r0) of Theorem 2's proof, λ(D) = 1.
  const double r0 = 1e-3;
  const double am = std::max(1 + T * wb + 2 * gamma, c.sigma);
  const double d1 = std::sqrt(r0 * r0 + 16 * std::sqrt(am) * r0);
  const double d2 = std::sqrt((2 * std::exp(am * r0 * r0) - 2) / std::min(1.0, c.sigma));
  const double d = std::max(d1, d2);
  const double dbar = C1 * std::sqrt(0.5) * d + C2;
  const double Delta0 = 2 * T * dbar * dbar / (mu * kw * 2 * a);
  const double M0 = std::sqrt(std::max(1 + T * wb + 2 * gamma, Delta0) /
                              std::min(1.0, 2 * T * C2 * C2 / (mu * kw * 2 * a))) *
                    r0;
  const KExpBound k = kexp_bound(r0, in, g, c);
  expect_rel(k.delta1, d1, 1e-13, "delta1");
  expect_rel(k.delta2, d2, 1e-10, "delta2");  // expm1 vs exp − 1
  expect_rel(k.delta_bar, dbar, 1e-12, "delta_bar");
  expect_rel(k.Delta0, Delta0, 1e-12, "Delta0");
  expect_rel(k.M0, M0, 1e-12, "M0");
  expect_rel(kexp_M0(r0, in, g, c), M0, 1e-12, "kexp_M0");
}

// ---------------------------------------------------------------------------------------
TEST(Certificates, DMakesQPositiveDefiniteOnRandomMMatrices) {
  std::mt19937 rng(20240601u);
  std::uniform_real_distribution<double> weight(0.05, 3.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 12);
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i + 1;
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<Edge> edges;
    std::vector<std::vector<bool>> has(n + 1, std::vector<bool>(n + 1, false));
    // A random spanning tree rooted at the leader: each robot hears an earlier node.
    for (int k = 0; k < n; ++k) {
      const int parent = k == 0 ? 0 : (rng() % (k + 1) == 0 ? 0 : order[rng() % k]);
      edges.push_back({parent, order[k], weight(rng)});
      has[parent][order[k]] = true;
    }
    const double p = 0.6 * unit(rng);
    for (int from = 0; from <= n; ++from)
      for (int to = 1; to <= n; ++to)
        if (from != to && !has[from][to] && unit(rng) < p) {
          edges.push_back({from, to, weight(rng)});
          has[from][to] = true;
        }
    const Digraph graph(n, edges);
    ASSERT_TRUE(graph.has_spanning_tree_from_leader());
    const Eigen::MatrixXd H = graph.H();
    const GraphCertificate g = graph_certificate(H);
    ASSERT_EQ(g.D.rows(), n);
    EXPECT_GT(g.D.diagonal().minCoeff(), 0.0) << "trial " << trial;
    EXPECT_TRUE(g.D.isDiagonal());
    const Eigen::MatrixXd Q = g.D * H + H.transpose() * g.D;
    EXPECT_LE((Q - g.Q).norm(), 1e-13 * Q.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Q);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << "trial " << trial << " n " << n;
    EXPECT_NEAR(g.lambda_min_Q, es.eigenvalues().minCoeff(), 1e-12 * es.eigenvalues().maxCoeff());
    // Q η = ξ./η + 1 (the identity behind the construction).
    const Eigen::VectorXd eta = H.lu().solve(Eigen::VectorXd::Ones(n));
    const Eigen::VectorXd xi = H.transpose().lu().solve(Eigen::VectorXd::Ones(n));
    EXPECT_LE((Q * eta - (xi.cwiseQuotient(eta).array() + 1.0).matrix()).norm(),
              1e-10 * (1.0 + xi.cwiseQuotient(eta).norm()));
    EXPECT_GT(g.eigenvalues_H.real().minCoeff(), 0.0);
    // Spectral norms.
    EXPECT_NEAR(g.norm_H, Eigen::JacobiSVD<Eigen::MatrixXd>(H).singularValues()(0), 1e-12 * g.norm_H);
  }
}

TEST(Certificates, RejectsMatricesThatAreNotNonsingularMMatrices) {
  // No spanning tree: robot 2 hears nobody → singular H.
  EXPECT_THROW(graph_certificate(Digraph(2, {{0, 1, 1.0}}).H()), std::domain_error);
  // Cycle among followers, nobody hears the leader: H is a Laplacian, singular.
  EXPECT_THROW(graph_certificate(Digraph(2, {{1, 2, 1.0}, {2, 1, 1.0}}).H()), std::domain_error);
  // A positive off-diagonal entry.
  Eigen::MatrixXd Z(2, 2);
  Z << 1, 0.5, 0, 1;
  EXPECT_THROW(graph_certificate(Z), std::domain_error);
  // A Z-matrix with an eigenvalue of negative real part.
  Eigen::MatrixXd N(2, 2);
  N << 1, -2, -2, 1;
  EXPECT_THROW(graph_certificate(N), std::domain_error);
  EXPECT_THROW(graph_certificate(Eigen::MatrixXd(0, 0)), std::domain_error);
  EXPECT_THROW(graph_certificate(Eigen::MatrixXd::Ones(2, 3)), std::domain_error);
  // Bad scalar inputs.
  CertificateInputs in = paper_like_inputs();
  const GraphCertificate g = graph_certificate(in.H);
  in.mu = 0.0;
  EXPECT_THROW(certificate_constants(in, g), std::invalid_argument);
  in = paper_like_inputs();
  in.H = Eigen::MatrixXd::Identity(4, 4);
  EXPECT_THROW(certificate_constants(in, g), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------
// C0 = max_{W≥0} f(W), f = (C1 W + C2 √W)/(1 + W): exact closed form vs dense maximisation.
double f_C0(double C1, double C2, double W) { return (C1 * W + C2 * std::sqrt(W)) / (1.0 + W); }

void check_C0(double C1, double C2, double C0, double W_star) {
  // Dense grid in s = √W on [0, s_max], s_max well beyond the maximiser.
  const double s_max = 20.0 * std::max(1.0, std::sqrt(W_star));
  const int n = 200000;
  double best = 0.0, best_s = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double s = s_max * i / n;
    const double v = f_C0(C1, C2, s * s);
    EXPECT_LE(v, C0 * (1.0 + 4 * kEps)) << "grid value above C0 at s = " << s;
    if (v > best) {
      best = v;
      best_s = s;
    }
  }
  // Tail: f → C1 from below/above as W → ∞; C0 must dominate far points too.
  for (double W : {1e3, 1e6, 1e9, 1e12, 1e15})
    EXPECT_LE(f_C0(C1, C2, W), C0 * (1.0 + 4 * kEps));
  // Refine the best grid point with Brent's method.
  const double h = s_max / n;
  const auto r = boost::math::tools::brent_find_minima(
      [&](double s) { return -f_C0(C1, C2, s * s); }, std::max(0.0, best_s - h), best_s + h,
      std::numeric_limits<double>::digits);
  const double numeric = std::max(best, -r.second);
  EXPECT_LE(std::abs(numeric - C0), 1e-12 * C0) << "C1 " << C1 << " C2 " << C2;
  EXPECT_NEAR(std::sqrt(W_star), r.first, 1e-6 * std::sqrt(W_star));
  EXPECT_GE(C0, C1);  // the W → ∞ limit
}

TEST(Certificates, C0IsTheExactMaximum) {
  const CertificateInputs in = paper_like_inputs();
  const GraphCertificate g = graph_certificate(in.H);
  const Constants c = certificate_constants(in, g);
  check_C0(c.C1, c.C2, c.C0, c.W_at_C0);
  // The closed form on its own, over a range of ratios C2/C1 (Graph-independent).
  for (const auto& [C1, C2] : std::vector<std::pair<double, double>>{
           {1.0, 1.0}, {2.0, 0.01}, {0.01, 5.0}, {3.0, 300.0}, {1e-3, 1e-3}}) {
    CertificateInputs one{Eigen::MatrixXd::Constant(1, 1, 1.0), 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.01};
    // Choose ω̄ and M so that C1 = 2 k_ω ω̄ ‖H‖ and C2 hit the targets (k_ω = ‖H‖ = 1).
    one.omega_bar = C1 / 2.0;
    one.mu = one.T * one.omega_bar * one.omega_bar;
    const GraphCertificate g1 = graph_certificate(one.H);
    Constants c1 = certificate_constants(one, g1);
    one.M = C2 / (c1.C2 / one.M);
    c1 = certificate_constants(one, g1);
    ASSERT_NEAR(c1.C1, C1, 1e-15 * C1);
    ASSERT_NEAR(c1.C2, C2, 1e-13 * C2);
    check_C0(c1.C1, c1.C2, c1.C0, c1.W_at_C0);
  }
  // C2 = 0 (M = 0): the supremum is the limit C1, approached as W → ∞.
  CertificateInputs zero = in;
  zero.M = 0.0;
  const Constants cz = certificate_constants(zero, g);
  EXPECT_EQ(cz.C0, cz.C1);
  EXPECT_TRUE(std::isinf(cz.W_at_C0));
  const SamplingBounds bz = sampling_bounds(zero, g, cz);
  EXPECT_TRUE(std::isinf(bz.T2_star_a));
  EXPECT_TRUE(std::isfinite(bz.T2_star_b));  // C5 = 0: T2*_b = 3C̄0/(4 C4 L3)
  EXPECT_NEAR(bz.T2_star_b, 3 * cz.C0bar / (4 * cz.C4 * cz.L3), 1e-15 * bz.T2_star_b);
}

// ---------------------------------------------------------------------------------------
double spectral_radius(const Eigen::MatrixXd& A) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues().cwiseAbs().maxCoeff();
}

TEST(Certificates, ThetaLimitSeparatesConvergenceFromDivergence) {
  const Eigen::MatrixXd H = paper_H();
  const double kw = 0.5;
  const double limit = theta_limit(H, kw);
  // Brute force over eigenvalues, written differently: |1 − k_ω T λ| = 1 at T = limit.
  const Eigen::VectorXcd lam = Eigen::EigenSolver<Eigen::MatrixXd>(H, false).eigenvalues();
  double hit = 0.0;
  for (int i = 0; i < lam.size(); ++i) hit = std::max(hit, std::abs(1.0 - kw * limit * lam(i)));
  EXPECT_NEAR(hit, 1.0, 1e-12);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd A_in = I - kw * (0.99 * limit) * H, A_out = I - kw * (1.01 * limit) * H;
  EXPECT_LT(spectral_radius(A_in), 1.0);
  EXPECT_GT(spectral_radius(A_out), 1.0);
  // Iterate θ̄_{k+1} = (I − k_ω T0 H) θ̄_k from a generic start.
  Eigen::VectorXd th_in(4), th_out(4);
  th_in << 1.0, -0.7, 0.3, 2.0;
  th_out = th_in;
  for (int k = 0; k < 20000; ++k) {
    th_in = A_in * th_in;
    th_out = A_out * th_out;
  }
  EXPECT_LT(th_in.norm(), 1e-6);
  EXPECT_GT(th_out.norm(), 1e6);
  // The paper's T0 = 0.04 is far inside.
  EXPECT_GT(limit, 0.04);
  EXPECT_THROW(theta_limit(Eigen::MatrixXd::Constant(1, 1, -1.0), kw), std::domain_error);
}

// ---------------------------------------------------------------------------------------
TEST(Certificates, T2StarRootsAndContractionFactors) {
  const CertificateInputs in = paper_like_inputs();
  const GraphCertificate g = graph_certificate(in.H);
  const Constants c = certificate_constants(in, g);
  const SamplingBounds b = sampling_bounds(in, g, c);
  // T2*_b solves C6(T) = C4C5T² + (C4L3 + C2)T = 3C̄0/4, i.e. χ(T) = 1 there.
  const double T = b.T2_star_b;
  const double C6 = c.C4 * c.C5 * T * T + (c.C4 * c.L3 + c.C2) * T;
  EXPECT_NEAR(C6, 0.75 * c.C0bar, 1e-14 * c.C0bar);
  // ϱ < 1 exactly when T0 < T1*.
  for (double f : {0.5, 0.99}) {
    CertificateInputs x = in;
    x.T0 = f * b.T1_star;
    EXPECT_LT(sampling_bounds(x, g, c).rho, 1.0);
  }
  CertificateInputs x = in;
  x.T0 = 1.01 * b.T1_star;
  EXPECT_GT(sampling_bounds(x, g, c).rho, 1.0);
  // χ ∈ (0, 1) below T2*.
  x.T0 = 0.9 * b.T2_star;
  const double chi = sampling_bounds(x, g, c).chi;
  EXPECT_GT(chi, 0.0);
  EXPECT_LT(chi, 1.0);
  EXPECT_EQ(b.T_star, std::min(b.T1_star, b.T2_star));
  EXPECT_LE(b.T_star, b.theta_limit);  // T1* is conservative
}

TEST(Certificates, KExpBoundIsClassK) {
  const CertificateInputs in = paper_like_inputs();
  const GraphCertificate g = graph_certificate(in.H);
  const Constants c = certificate_constants(in, g);
  EXPECT_EQ(kexp_M0(0.0, in, g, c), 0.0);
  double prev = 0.0;
  for (double r0 : {1e-8, 1e-6, 1e-5, 3e-5, 1e-4}) {
    const KExpBound k = kexp_bound(r0, in, g, c);
    EXPECT_GT(k.M0, prev);
    EXPECT_GE(k.M0, r0);  // M0(r0) ≥ r0 (the bound at t = t0)
    EXPECT_EQ(k.delta, std::max(k.delta1, k.delta2));
    prev = k.M0;
  }
  // Large r0 overflows to +∞ (δ2 has e^{λmax max{·,σ} r0²}).
  EXPECT_TRUE(std::isinf(kexp_M0(1.0, in, g, c)));
  EXPECT_THROW(kexp_M0(-1.0, in, g, c), std::invalid_argument);
}

}  // namespace
}  // namespace cotrack::analysis
