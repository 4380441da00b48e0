#pragma once
// Measuring the leader's constants of Assumptions 1 and 2 on a finite horizon.
//
//   Assumption 1:  max_{t≥0} {|x0(t)|, |y0(t)|} ≤ M.
//   Assumption 2:  max_{t≥0} {|ω0(t)|, |ω̇0(t)|} ≤ ω̄,  and
//                  ∫_t^{t+T} ω0²(τ) dτ ≥ μ > 0 for all t ≥ 0 (ω0 persistently exciting).
//
// A finite horizon [0, t_h] can measure these numbers but cannot prove the assumptions,
// which speak of all t ≥ 0; every note says so. Methods:
//
// omega_bar: sup|ω0| and sup|ω̇0| over [0, t_h], each by dense uniform sampling
//   (SupOptions::samples points, endpoints included), then Brent's method
//   (boost::math::tools::brent_find_minima on −|f|) on the bracket [t_{i−1}, t_{i+1}] of
//   each of the SupOptions::refine largest sampled local maxima; the result is the
//   largest value seen (sampled or refined), so it never falls below a sample.
//   ω̄ = max(sup|ω0|, sup|ω̇0|). Pass iff every sample is finite and ω̄ > 0.
//
// pe: μ(T) = inf_{t ∈ [0, t_h − T]} F(t),  F(t) = ∫_t^{t+T} ω0²(τ) dτ, F evaluated by
//   adaptive Gauss–Kronrod (Boost, 31 points, relative tolerance PEOptions::tolerance);
//   dense uniform sampling of t (PEOptions::samples, endpoints included), then Brent's
//   method on F in the bracket of each of the PEOptions::refine smallest sampled local
//   minima; μ = the smallest value seen. Pass iff T ≤ t_h, every value is finite and
//   μ > 1e-12 · max F (quadrature noise on an identically zero window is not excitation).
//
// Default PE window: T = 2π/ω̄ (default_pe_window) — the time one full turn takes at the
// largest rate the leader may turn. Any T > 0 with μ > 0 satisfies Assumption 2, and the
// constants depend on the choice (ε ∝ T/μ, C̄0 ∝ μ/T); 2π/ω̄ is a scale-aware default for
// turning leaders (for a sinusoidal ω0 of unit amplitude it is one period).
//
// M: max over the caller's sampled leader positions of max(|x0|, |y0|). Pass iff at least
//   one sample is given and all are finite.

#include <array>
#include <cstddef>
#include <functional>
#include <span>
#include <string>

namespace cotrack::analysis {

using TimeFunction = std::function<double(double)>;

struct SupOptions {
  std::size_t samples = 20001;  ///< uniform samples on [0, horizon], endpoints included
  std::size_t refine = 16;      ///< local maxima refined with Brent's method
};

struct OmegaBarCheck {
  double value = 0.0;  ///< ω̄ = max(sup|ω0|, sup|ω̇0|)
  bool pass = false;
  std::string note;
  double sup_omega0 = 0.0, t_sup_omega0 = 0.0;          ///< sup|ω0| and where
  double sup_omega0_dot = 0.0, t_sup_omega0_dot = 0.0;  ///< sup|ω̇0| and where
  double horizon = 0.0;
};

/// ω̄ of Assumption 2 on [0, horizon]; omega0_dot is the caller's ω̇0 (analytic or numeric).
OmegaBarCheck omega_bar(const TimeFunction& omega0, const TimeFunction& omega0_dot,
                        double horizon, const SupOptions& options = {});

/// The default PE window T = 2π/ω̄.
double default_pe_window(double omega_bar);

struct PEOptions {
  std::size_t samples = 2001;  ///< uniform samples of t on [0, horizon − T]
  std::size_t refine = 8;      ///< local minima refined with Brent's method
  double tolerance = 1e-12;    ///< relative tolerance of each Gauss–Kronrod integral
  unsigned max_depth = 12;     ///< bisection depth (≤ 2^12 subintervals; bounds the cost)
};

struct PECheck {
  double value = 0.0;  ///< μ = inf_t ∫_t^{t+T} ω0²
  bool pass = false;
  std::string note;
  double T = 0.0;       ///< the window used
  double t_inf = 0.0;   ///< where the infimum is attained
  double horizon = 0.0;
};

/// μ(T) of Assumption 2 on [0, horizon] (windows [t, t+T] ⊂ [0, horizon]).
PECheck pe(const TimeFunction& omega0, double T, double horizon, const PEOptions& options = {});

/// ∫_t^{t+T} ω0² by the same quadrature pe() uses.
double pe_window_integral(const TimeFunction& omega0, double t, double T,
                          const PEOptions& options = {});

struct MCheck {
  double value = 0.0;  ///< M = max_k max(|x0_k|, |y0_k|)
  bool pass = false;
  std::string note;
  std::size_t index = 0;  ///< the sample attaining it
};

/// M of Assumption 1 from sampled leader positions (x0, y0).
MCheck M(std::span<const std::array<double, 2>> positions);

}  // namespace cotrack::analysis
