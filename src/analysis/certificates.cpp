#include "cotrack/analysis/certificates.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

namespace cotrack::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double spectral_norm(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return 0.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);  // singular values only
  return svd.singularValues()(0);
}

bool positive_finite(double x) { return std::isfinite(x) && x > 0.0; }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("certificate_constants: " + what);
}

void check_inputs(const CertificateInputs& in, const GraphCertificate& g) {
  require(positive_finite(in.kv), "k_v must be positive and finite");
  require(positive_finite(in.komega), "k_omega must be positive and finite");
  require(positive_finite(in.omega_bar), "omega_bar must be positive and finite");
  require(positive_finite(in.T), "the PE window T must be positive and finite");
  require(positive_finite(in.mu), "the PE level mu must be positive and finite");
  require(std::isfinite(in.M) && in.M >= 0.0, "M must be finite and >= 0");
  require(g.H.size() > 0 && g.D.size() > 0, "empty graph certificate");
  // The constants use g's spectral data only; a different in.H is a caller mistake.
  require(in.H.size() == 0 || (in.H.rows() == g.H.rows() && in.H.cols() == g.H.cols() &&
                               in.H == g.H),
          "inputs.H differs from the H of the graph certificate");
}

}  // namespace

GraphCertificate graph_certificate(const Eigen::MatrixXd& H) {
  const auto n = H.rows();
  if (n == 0 || H.cols() != n)
    throw std::domain_error("graph_certificate: H must be square and non-empty");
  if (!H.allFinite()) throw std::domain_error("graph_certificate: H has non-finite entries");
  // Z-matrix: off-diagonal entries ≤ 0. (The paper's Notation says "non-negative", a slip:
  // H = L + diag(a_i0) has h_ij = −a_ij ≤ 0, and M-matrices are Z-matrices.)
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (i != j && H(i, j) > 0.0)
        throw std::domain_error("graph_certificate: H is not an M-matrix (H(" +
                                std::to_string(i) + "," + std::to_string(j) + ") > 0)");

  GraphCertificate g;
  g.H = H;
  Eigen::EigenSolver<Eigen::MatrixXd> es(H, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success)
    throw std::domain_error("graph_certificate: eigenvalue computation failed");
  g.eigenvalues_H = es.eigenvalues();

  Eigen::FullPivLU<Eigen::MatrixXd> lu(H);
  if (!lu.isInvertible())
    throw std::domain_error(
        "graph_certificate: H is singular (no spanning tree rooted at the leader?)");
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
  const Eigen::VectorXd eta = lu.solve(ones);                  // η = H⁻¹ 1
  const Eigen::VectorXd xi = lu.transpose().solve(ones);       // ξ = H⁻ᵀ 1  (FullPivLU ᵀ)
  // For a Z-matrix, η > 0 (with Hη = 1 > 0) certifies a nonsingular M-matrix.
  if (!eta.allFinite() || !xi.allFinite() || eta.minCoeff() <= 0.0 || xi.minCoeff() <= 0.0)
    throw std::domain_error(
        "graph_certificate: H is not a nonsingular M-matrix (H^-1 1 or H^-T 1 not positive)");
  if (g.eigenvalues_H.real().minCoeff() <= 0.0)
    throw std::domain_error(
        "graph_certificate: H has an eigenvalue with non-positive real part");

  // D = diag(ξ_i / η_i)  (the constructive D of [Qu 2009, Thm 4.25]; see the header).
  const Eigen::VectorXd d = xi.cwiseQuotient(eta);
  g.D = d.asDiagonal();
  g.Q = g.D * H + H.transpose() * g.D;                        // Q ≜ DH + HᵀD  (der-V0)
  g.Q = 0.5 * (g.Q + g.Q.transpose());                        // exact symmetry
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> qs(g.Q, Eigen::EigenvaluesOnly);
  if (qs.info() != Eigen::Success)
    throw std::domain_error("graph_certificate: eigenvalues of Q failed");
  g.lambda_min_Q = qs.eigenvalues()(0);
  if (!(g.lambda_min_Q > 0.0))
    throw std::domain_error("graph_certificate: Q = DH + H^T D is not positive definite");
  g.lambda_min_D = d.minCoeff();
  g.lambda_max_D = d.maxCoeff();
  g.norm_H = spectral_norm(H);
  g.norm_DH = spectral_norm(g.D * H);
  return g;
}

Constants certificate_constants(const CertificateInputs& in, const GraphCertificate& g) {
  check_inputs(in, g);
  const double kv = in.kv, kw = in.komega, M = in.M, wb = in.omega_bar, T = in.T, mu = in.mu;
  const double lQ = g.lambda_min_Q, lDmin = g.lambda_min_D, lDmax = g.lambda_max_D;
  const double nH = g.norm_H;

  Constants c;
  c.phi_bound_holds = wb <= 1.0;
  // Appendix, proof of Claim 1: ε = (T/μ)(ω̄ + k_v ω̄ λmax(D)).
  c.epsilon = (T / mu) * (wb + kv * wb * lDmax);
  const double eps = c.epsilon;
  // Claim 1: the smallest admissible γ.
  c.gamma = std::max(2.0 / (kv * lQ) *
                             (kv * eps * wb * nH * nH / 2.0 + eps * wb * lDmax / 2.0 +
                              2.0 * wb * wb * lDmax) -
                         1.0,
                     wb);
  const double g1 = 1.0 + c.gamma + T * wb + wb;  // (1 + γ + Tω̄ + ω̄) of C2 and C4
  // (der-w1-02), Appendix.
  c.C1 = 2.0 * kw * wb * nH;
  c.C2 = 2.0 * std::sqrt(2.0) * kw * M * g1 * std::sqrt(lDmax) * nH;
  // (eq-W-uuu): C0 = max_{W≥0} (C1 W + C2 √W)/(1+W), exactly. With s = √W the stationary
  // condition is the quadratic C2 s² − 2C1 s − C2 = 0, positive root
  // s* = (C1 + √(C1² + C2²))/C2, value (C1 + √(C1² + C2²))/2 ≥ C1 = lim_{W→∞}.
  if (c.C2 > 0.0) {
    const double r = std::hypot(c.C1, c.C2);
    const double s_star = (c.C1 + r) / c.C2;
    c.W_at_C0 = s_star * s_star;
    c.C0 = std::max(0.5 * (c.C1 + r), c.C1);
  } else {
    c.W_at_C0 = kInf;  // supremum C1, approached as W → ∞
    c.C0 = c.C1;
  }
  c.C0bar = mu / (T * (1.0 + T * wb + 2.0 * c.gamma));                   // (eq-W-uuu)
  c.sigma = 2.0 * c.C0 * c.C0 / (lQ * kw * c.C0bar);                     // (omega)
  c.C3 = std::min(c.C0bar / 4.0, kw * lQ / (4.0 * lDmax));                // (eq-Kexp)
  // Theorem 3.
  c.h1 = kw * lQ / lDmax;                                                 // (sp-v0-2)
  c.h2 = 2.0 * kw * kw * nH * g.norm_DH / lDmin;                          // (sp-v0-2)
  c.C4 = 2.0 * kv * g1 * std::sqrt(lDmax) * nH;                           // (sp-der-w1)
  const double ratio = std::sqrt(lDmax / lDmin);
  c.L1 = kv * nH * ratio;                                                 // (sp-sv1)
  c.L2 = 2.0 * kw * M * nH * ratio;                                       // (sp-sv1)
  c.L3 = std::sqrt(2.0 / lDmin) * (kv * nH + kw * c.C0bar * nH / (4.0 * c.C1) + wb);
  c.C5 = std::sqrt(2.0) * kw * M * nH;                                    // (add-boundx)
  return c;
}

SamplingBounds sampling_bounds(const CertificateInputs& in, const GraphCertificate& g,
                               const Constants& c) {
  check_inputs(in, g);
  if (!positive_finite(in.T0))
    throw std::invalid_argument("sampling_bounds: T0 must be positive and finite");
  const double T0 = in.T0;
  SamplingBounds b;
  b.T1_star = c.h1 / c.h2;
  b.T2_star_a = c.C2 > 0.0 ? 3.0 * c.C0bar / (4.0 * c.C2) : kInf;
  // Paper: (−β + √(β² + 3C̄0C4C5)) / (2C4C5), β = C2 + C4L3. Rationalised (same value,
  // no cancellation, finite for C5 = 0): 3C̄0 / (2(β + √(β² + 3C̄0C4C5))).
  const double beta = c.C2 + c.C4 * c.L3;
  const double disc = beta * beta + 3.0 * c.C0bar * c.C4 * c.C5;
  b.T2_star_b = 3.0 * c.C0bar / (2.0 * (beta + std::sqrt(disc)));
  b.T2_star = std::min(b.T2_star_a, b.T2_star_b);
  b.T_star = std::min(b.T1_star, b.T2_star);
  b.theta_limit = theta_limit(g.H, in.komega);
  // (sp-rho)
  const double q = c.h2 * T0 / c.h1;
  b.rho = std::exp(-c.h1 * T0 / 2.0) * (1.0 - q) + q;
  // (3.3-w1), (eq-chi)
  b.C6 = c.C4 * c.C5 * T0 * T0 + (c.C4 * c.L3 + c.C2) * T0;
  if (T0 < b.T2_star) {
    const double p = 4.0 * b.C6 / (3.0 * c.C0bar);
    b.chi = std::exp(-3.0 * c.C0bar * T0 / 8.0) * (1.0 - p) + p;
  } else {
    b.chi = kNaN;
  }
  b.T0_admissible = T0 < b.T_star;
  return b;
}

KExpBound kexp_bound(double r0, const CertificateInputs& in, const GraphCertificate& g,
                     const Constants& c) {
  check_inputs(in, g);
  if (!(std::isfinite(r0) && r0 >= 0.0))
    throw std::invalid_argument("kexp_bound: r0 must be finite and >= 0");
  const double lmax = g.lambda_max_D, lmin = g.lambda_min_D;
  const double mu = in.mu, T = in.T, kw = in.komega, lQ = g.lambda_min_Q;
  const double muTC = mu / (T * c.C0bar);  // = 1 + Tω̄ + 2γ, kept as printed
  const double a = std::max(muTC, c.sigma);

  KExpBound k;
  k.r0 = r0;
  k.C3 = c.C3;
  // Case 1 (W1 ≤ 7): (add-3.2-01) and (add-3.2-02).
  k.delta1 = std::sqrt(lmax / lmin * r0 * r0 + 16.0 * std::sqrt(lmax * a) / lmin * r0);
  // Case 2 (W1 ≥ 7): 2e^{x} − 2 = 2 expm1(x), +∞ once x > ~709.
  k.delta2 = std::sqrt(2.0 * std::expm1(lmax * a * r0 * r0) / (lmin * std::min(1.0, c.sigma)));
  k.delta = std::max(k.delta1, k.delta2);
  k.delta_bar = c.C1 * std::sqrt(lmax / 2.0) * k.delta + c.C2;
  k.Delta0 = 2.0 * T / (mu * kw * lQ) * k.delta_bar * k.delta_bar;
  const double lower = std::min(1.0, 2.0 * T * c.C2 * c.C2 / (mu * kw * lQ));
  if (r0 == 0.0) {
    k.M0 = 0.0;  // M0 is class K: M0(0) = 0 (avoid 0·∞ when C2 = 0)
  } else {
    k.M0 = std::sqrt(std::max(muTC, k.Delta0) * lmax / (lower * lmin)) * r0;
  }
  return k;
}

double kexp_M0(double r0, const CertificateInputs& in, const GraphCertificate& g,
               const Constants& c) {
  return kexp_bound(r0, in, g, c).M0;
}

double theta_limit(const Eigen::MatrixXd& H, double komega) {
  if (!positive_finite(komega))
    throw std::invalid_argument("theta_limit: k_omega must be positive and finite");
  if (H.rows() == 0 || H.cols() != H.rows())
    throw std::domain_error("theta_limit: H must be square and non-empty");
  Eigen::EigenSolver<Eigen::MatrixXd> es(H, false);
  if (es.info() != Eigen::Success)
    throw std::domain_error("theta_limit: eigenvalue computation failed");
  // |1 − k_ω T0 λ|² < 1 ⇔ T0 (k_ω |λ|² T0 − 2 Re λ) < 0 ⇔ T0 < 2 Re λ/(k_ω |λ|²).
  double limit = kInf;
  for (const std::complex<double>& lambda : es.eigenvalues()) {
    if (!(lambda.real() > 0.0))
      throw std::domain_error("theta_limit: H has an eigenvalue with Re <= 0");
    limit = std::min(limit, 2.0 * lambda.real() / (komega * std::norm(lambda)));
  }
  return limit;
}

}  // namespace cotrack::analysis
