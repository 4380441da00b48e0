#pragma once
// The Lyapunov functions of Theorems 1–3, evaluated along a trajectory.
//
// Error coordinates x̄, ȳ, θ̄ ∈ R^N of (error-sys); D is the diagonal matrix of
// graph_certificate() (any positive diagonal D with DH + HᵀD ≻ 0 works):
//
//     V0 = ½ θ̄ᵀ D θ̄                                                          (V0)
//     V1 = ½ (x̄ᵀ D x̄ + ȳᵀ D ȳ)                                                (SLF-V1)
//     φ(t) = 1 + (2/T) ∫_{t−T}^{t} ∫_s^t ω0²(τ) dτ ds                        (Claim 1)
//          = 1 + (2/T) ∫_{t−T}^{t} (τ − t + T) ω0²(τ) dτ
//       (swap the order: τ ∈ [t−T, t] is counted for every s ∈ [t−T, τ], a length
//        τ − t + T), integrated by adaptive Gauss–Kronrod (Boost, 31 points).
//     W1 = (φ(t) + γ) V1 − ω0(t) x̄ᵀ D ȳ                                      (SLF-nominal)
//     W2 = ln(1 + W1)                                                         (Weq)
//     W3 = ∫_0^{W2} (e^s − 1)/e^s ds = W2 − 1 + e^{−W2} = ln(1+W1) − W1/(1+W1)  (Weq)
//     Ω  = W3 + σ V0                                                          (omega)
//
// W3 is evaluated without cancellation: by its Taylor series Σ_{k≥2} (−W2)^k/k! for
// |W2| < 1/2, else as W2 + expm1(−W2); W2 by log1p. With γ ≥ ω̄ (Claim 1) W1 ≥ V1 ≥ 0;
// for smaller γ, W1 may be negative and W2, W3 are NaN once W1 ≤ −1.
//
// φ at times t < T needs ω0 on [t − T, 0), before the leader starts: the paper is silent.
// Default (PreHistory::as_given): ω0(τ) is whatever the function returns for τ < 0 — the
// closed-form leader's expression continued backwards. For the paper's leader,
// ω0 = 0.8 − 1/√(400t + 800) is real only for t > −2, so φ(t) is undefined (throws) for
// t < T − 2 with the default. PreHistory::hold_initial uses ω0(τ) = ω0(0) for τ < 0 instead.
// PreHistory::repeat_first_window uses ω0(τ) = ω0(τ + T) on [−T, 0) (t ≥ 0 only): the first
// window [0, T] played once before the start, so that ∫_{t−T}^{t} ω0² = ∫_0^T ω0² for t ∈ [0, T]
// and the window integral of φ is never below Assumption 2's μ (inf over t ≥ 0), while
// |ω0| ≤ ω̄ still holds. `cotrack analyze` and `run --lyapunov` use it (docs/analysis.md).
// phi() throws std::domain_error when the integral is not finite.

#include <Eigen/Dense>
#include <functional>

namespace cotrack::analysis {

/// A scalar function of time, such as ω0(t).
using TimeFunction = std::function<double(double)>;

struct PhiOptions {
  enum class PreHistory {
    as_given,      ///< evaluate ω0(τ) for τ < 0 as the function defines it (default)
    hold_initial,  ///< ω0(τ) = ω0(0) for τ < 0
    repeat_first_window,  ///< ω0(τ) = ω0(τ + T) for τ ∈ [−T, 0); needs t ≥ 0
  };
  PreHistory pre_history = PreHistory::as_given;
  double tolerance = 1e-12;  ///< relative error target of the Gauss–Kronrod quadrature
  unsigned max_depth = 12;   ///< bisection depth (≤ 2^12 subintervals; bounds the cost)
};

/// (V0)
double V0(const Eigen::VectorXd& theta_bar, const Eigen::MatrixXd& D);
/// (SLF-V1)
double V1(const Eigen::VectorXd& x_bar, const Eigen::VectorXd& y_bar, const Eigen::MatrixXd& D);
/// φ(t) of Claim 1 with PE window T > 0.
double phi(double t, double T, const TimeFunction& omega0, const PhiOptions& options = {});
/// (SLF-nominal), given φ(t) and ω0(t) already evaluated.
double W1(double phi_t, double gamma, double omega0_t, const Eigen::VectorXd& x_bar,
          const Eigen::VectorXd& y_bar, const Eigen::MatrixXd& D);
/// (Weq): ln(1 + W1).
double W2(double W1);
/// (Weq) in closed form, as a function of W2: W2 − 1 + e^{−W2}.
double W3(double W2);
/// (Weq) as a function of W1: ln(1 + W1) − W1/(1 + W1).
double W3_of_W1(double W1);
/// (omega): W3 + σ V0.
double Omega(double W3, double sigma, double V0);

/// What a trajectory evaluation needs besides the state.
struct LyapunovParameters {
  Eigen::MatrixXd D;
  double gamma = 0.0;  ///< Constants::gamma
  double sigma = 0.0;  ///< Constants::sigma
  double T = 0.0;      ///< PE window of Assumption 2
  PhiOptions phi;
};

struct LyapunovValues {
  double V0 = 0.0, V1 = 0.0, phi = 0.0, omega0 = 0.0, W1 = 0.0, W2 = 0.0, W3 = 0.0,
         Omega = 0.0;
};

/// All of the above at time t for the state (x̄, ȳ, θ̄).
LyapunovValues lyapunov_values(double t, const Eigen::VectorXd& x_bar,
                               const Eigen::VectorXd& y_bar, const Eigen::VectorXd& theta_bar,
                               const LyapunovParameters& p, const TimeFunction& omega0);

}  // namespace cotrack::analysis
