#pragma once
// The constants of the paper's stability certificates (Theorems 1–3, Claim 1 and the
// Remark after the numerical example), evaluated symbol by symbol.
//
// ── Graph part (Step 1 of Theorem 1's proof) ─────────────────────────────────────────
// H of (CL-00) must be a nonsingular M-matrix (off-diagonal entries ≤ 0, every eigenvalue
// with Re λ > 0); under Assumption 3 it is. The paper takes "a positive diagonal D with
// Q ≜ DH + HᵀD ≻ 0" from [Qu 2009, Thm 4.25] without fixing one. cotrack uses the
// standard constructive choice of that theorem (also Zhang–Lewis–Das 2011, Lemma 3):
//
//     η = H⁻¹ 1 > 0,   ξ = H⁻ᵀ 1 > 0,   D = diag(ξ_1/η_1, …, ξ_N/η_N),
//
// not normalised. Why Q ≻ 0: Q is symmetric with off-diagonals d_i h_ij + d_j h_ji ≤ 0,
// and, since Dη = ξ and Hη = 1, Hᵀξ = 1:  Q η = D 1 + Hᵀ ξ = ξ./η + 1 > 0 with η > 0.
// A Z-matrix with a positive vector mapped to a positive vector is a nonsingular
// M-matrix; being symmetric, Q is positive definite. The code verifies Q ≻ 0 anyway.
// NOTE: D is unique only up to such constructions and scalings; the constants below are
// NOT invariant under D → cD (ε, γ, C2, C4 mix λ_max(D) with scale-free terms), so the
// numbers depend on this choice. h1, h2, T1* and the θ-limit are scale invariant.
//
// ── Claim 1 (Appendix) ───────────────────────────────────────────────────────────────
//     ε  = (T/μ)(ω̄ + k_v ω̄ λ_max(D))                                  (Appendix)
//     γ  = max{ 2/(k_v λ_min(Q)) [k_v ε ω̄ ‖H‖²/2 + ε ω̄ λ_max(D)/2 + 2ω̄² λ_max(D)] − 1, ω̄ }
//          (the smallest value Claim 1 allows)
//     C1 = 2 k_ω ω̄ ‖H‖,   C2 = 2√2 k_ω M (1 + γ + Tω̄ + ω̄) √λ_max(D) ‖H‖     (der-w1-02)
// ── Theorem 1 ────────────────────────────────────────────────────────────────────────
//     C0  = max_{W ≥ 0} (C1 W + C2 √W)/(1 + W)                              (eq-W-uuu)
//         = (C1 + √(C1² + C2²))/2, attained at √W* = (C1 + √(C1² + C2²))/C2
//           (s = √W: d/ds = (C2 + 2C1 s − C2 s²)/(1+s²)² = 0; the value beats the
//            limit C1 of W → ∞ whenever C2 > 0; C2 = 0 gives the supremum C1, W* = ∞)
//     C̄0  = μ / (T (1 + Tω̄ + 2γ))                                          (eq-W-uuu)
//     σ   = 2 C0² / (λ_min(Q) k_ω C̄0)         (the smallest value allowed, (omega))
// ── Theorem 2 ────────────────────────────────────────────────────────────────────────
//     C3  = min{ C̄0/4, k_ω λ_min(Q)/(4 λ_max(D)) }                          (eq-Kexp)
//     M0(r0): see kexp_bound() below.
// ── Theorem 3 (sampled data) ─────────────────────────────────────────────────────────
//     h1 = k_ω λ_min(Q)/λ_max(D),   h2 = 2 k_ω² ‖H‖ ‖DH‖ / λ_min(D),   T1* = h1/h2 (sp-v0-2)
//     C4 = 2 k_v (1 + γ + Tω̄ + ω̄) √λ_max(D) ‖H‖                           (sp-der-w1)
//     L1 = k_v ‖H‖ √(λ_max(D)/λ_min(D)),  L2 = 2 k_ω M ‖H‖ √(λ_max(D)/λ_min(D))   (sp-sv1)
//     L3 = √(2/λ_min(D)) (k_v ‖H‖ + k_ω C̄0 ‖H‖/(4 C1) + ω̄),  C5 = √2 k_ω M ‖H‖  (add-boundx)
//     T2* = min{ 3C̄0/(4C2),  (−C2 − C4L3 + √((C2 + C4L3)² + 3C̄0C4C5)) / (2C4C5) }
//     T*  = min{T1*, T2*}                                      (Remark after Section IV)
//     ϱ  = e^{−h1T0/2}(1 − h2T0/h1) + h2T0/h1                                   (sp-rho)
//     C6 = C4C5T0² + (C4L3 + C2)T0,
//     χ  = e^{−3C̄0T0/8}(1 − 4C6/(3C̄0)) + 4C6/(3C̄0)                             (eq-chi)
//
// The exact recursion of (SP-CL-01) over one period is θ̄_{k+1} = (I − k_ω T0 H) θ̄_k, so
// θ̄ converges iff ρ(I − k_ω T0 H) < 1 ⇔ T0 < min_λ 2 Re λ/(k_ω |λ|²) (theta_limit): the
// sharp counterpart of the (conservative) T1*.
//
// Numerical choices (see docs/analysis.md): spectral norms by JacobiSVD; eigenvalues of
// symmetric matrices by SelfAdjointEigenSolver; the second term of T2* is evaluated in
// the algebraically identical, cancellation-free form 3C̄0 / (2(b + √(b² + c))),
// b = C2 + C4L3, c = 3C̄0C4C5, which is also finite when C5 = 0 (M = 0).
//
// Caveat carried over from the paper: Claim 1 uses 1 ≤ φ(t) ≤ 1 + Tω̄, but from the
// definition of φ one only gets φ ≤ 1 + Tω̄²; the two agree iff ω̄ ≤ 1. The constants are
// implemented as printed (with Tω̄); Constants::phi_bound_holds records whether ω̄ ≤ 1.

#include <Eigen/Dense>

namespace cotrack::analysis {

/// Raw inputs of every certificate: the graph matrix, the gains and the leader bounds.
struct CertificateInputs {
  Eigen::MatrixXd H;        ///< (CL-00)
  double kv = 1.0;          ///< k_v of (cont-00)
  double komega = 0.5;      ///< k_ω of (cont-00)
  double M = 0.0;           ///< Assumption 1: max_t {|x0|, |y0|} ≤ M
  double omega_bar = 0.0;   ///< Assumption 2: max_t {|ω0|, |ω̇0|} ≤ ω̄
  double T = 0.0;           ///< Assumption 2: PE window
  double mu = 0.0;          ///< Assumption 2: ∫_t^{t+T} ω0² ≥ μ
  double T0 = 0.04;         ///< sampling period of (cont-000)
};

/// D, Q and the spectral quantities of Step 1 of Theorem 1's proof.
struct GraphCertificate {
  Eigen::MatrixXd H, D, Q;
  Eigen::VectorXcd eigenvalues_H;
  double lambda_min_Q = 0.0, lambda_min_D = 0.0, lambda_max_D = 0.0;
  double norm_H = 0.0;   ///< ‖H‖ (spectral)
  double norm_DH = 0.0;  ///< ‖DH‖ (spectral)
};

/// D = diag(ξ_i/η_i), η = H⁻¹1, ξ = H⁻ᵀ1, and Q = DH + HᵀD.
/// Throws std::domain_error if H is not a (square, finite) nonsingular M-matrix, or if the
/// computed Q is not numerically positive definite.
GraphCertificate graph_certificate(const Eigen::MatrixXd& H);

/// Every constant of Claim 1 and Theorems 1–3 that does not depend on T0 or r0.
struct Constants {
  double epsilon = 0.0, gamma = 0.0;
  double C0 = 0.0, C0bar = 0.0, C1 = 0.0, C2 = 0.0, C3 = 0.0, C4 = 0.0, C5 = 0.0;
  double L1 = 0.0, L2 = 0.0, L3 = 0.0;
  double sigma = 0.0;
  double h1 = 0.0, h2 = 0.0;
  double W_at_C0 = 0.0;          ///< the maximiser W* of C0 (+∞ if C2 = 0)
  bool phi_bound_holds = false;  ///< ω̄ ≤ 1, i.e. the Appendix's φ ≤ 1 + Tω̄ is implied
};

/// Throws std::invalid_argument unless kv, kω, T, μ, ω̄ > 0, M ≥ 0 (all finite).
Constants certificate_constants(const CertificateInputs& in, const GraphCertificate& g);

/// The sampling-period bounds of Theorem 3 and the contraction factors at in.T0.
struct SamplingBounds {
  double T1_star = 0.0;     ///< h1/h2
  double T2_star = 0.0;     ///< min(T2_star_a, T2_star_b)
  double T2_star_a = 0.0;   ///< 3C̄0/(4C2) (+∞ if C2 = 0)
  double T2_star_b = 0.0;   ///< the root of C4C5T² + (C2 + C4L3)T − 3C̄0/4 = 0
  double T_star = 0.0;      ///< min(T1*, T2*)
  double theta_limit = 0.0; ///< sharp bound on T0 for the θ̄ recursion (not the paper's)
  double rho = 0.0;         ///< ϱ of (sp-rho) at T0, evaluated for any T0 (< 1 ⇔ T0 < T1*)
  double chi = 0.0;         ///< χ of (eq-chi) at T0; NaN if T0 ≥ T2* (not derived there)
  double C6 = 0.0;          ///< C4C5T0² + (C4L3 + C2)T0 (3.3-w1)
  bool T0_admissible = false;  ///< 0 < T0 < T*
};

SamplingBounds sampling_bounds(const CertificateInputs& in, const GraphCertificate& g,
                               const Constants& c);

/// The explicit K-exponential bound of Theorem 2's proof, for an initial radius r0:
///   a  = max{μ/(T C̄0), σ}
///   δ1 = √( λmax/λmin r0² + 16 √(λmax a) r0 / λmin )                      (add-3.2-01/02)
///   δ2 = √( (2e^{λmax a r0²} − 2) / (λmin min{1, σ}) )                     (ieq-wi-case2)
///   δ  = max{δ1, δ2},   δ̄ = C1 √(λmax/2) δ + C2,   Δ0 = 2T δ̄² / (μ k_ω λmin(Q))
///   M0 = √( max{μ/(T C̄0), Δ0} λmax / (min{1, 2T C2²/(μ k_ω λmin(Q))} λmin) ) r0
/// with λmax = λ_max(D), λmin = λ_min(D). δ2 overflows to +∞ for large r0 (so do the rest).
struct KExpBound {
  double r0 = 0.0;
  double delta1 = 0.0, delta2 = 0.0, delta = 0.0, delta_bar = 0.0, Delta0 = 0.0;
  double M0 = 0.0;
  double C3 = 0.0;  ///< the rate of (eq-Kexp): ‖state(t)‖ ≤ M0 e^{−C3 (t − t0)}
};

KExpBound kexp_bound(double r0, const CertificateInputs& in, const GraphCertificate& g,
                     const Constants& c);

/// M0(r0) of (eq-Kexp): kexp_bound(r0, …).M0.
double kexp_M0(double r0, const CertificateInputs& in, const GraphCertificate& g,
               const Constants& c);

/// ρ(I − k_ω T0 H) < 1 ⇔ T0 < min_λ 2 Re λ / (k_ω |λ|²). Throws std::domain_error if some
/// eigenvalue of H has Re λ ≤ 0 (then no T0 > 0 works).
double theta_limit(const Eigen::MatrixXd& H, double komega);

}  // namespace cotrack::analysis
