#pragma once
// The paper's Lyapunov functions evaluated along a simulated run, and its claims checked.
//
// At each output time, from the (error-sys) coordinates (x̄, ȳ, θ̄):
//   V0 = ½ θ̄ᵀDθ̄ (V0),  V1 = ½(x̄ᵀDx̄ + ȳᵀDȳ) (SLF-V1),  W1 = (φ(t)+γ)V1 − ω0 x̄ᵀDȳ
//   (SLF-nominal),  W3 = ln(1+W1) − W1/(1+W1) (Weq),  Ω = W3 + σV0 (omega),
//   ‖[x̄, ȳ, θ̄](t)‖ and the K-exponential envelope M0(r0)·e^{−C3 t} (eq-Kexp).
//
// Checks (each a claim of the paper; a violation means a bug or an error in the paper):
//   continuous law: Ω non-increasing (der-omega), up to Ω(t_j)·1e-9 + 1e-12 between two
//     output times — the integrator's error budget (tolerances 1e-12 per step);
//   sampled law with T0 < T1*: V0(t_{k+m}) ≤ ρ^{2m} V0(t_k) (sp-rho) between output times that
//     are sampling instants, up to the same relative 1e-9;
//   continuous law: ‖[x̄, ȳ, θ̄](t)‖ ≤ M0(r0) e^{−C3 t} (Theorem 2). For the sampled laws the
//     margin is reported too, but not counted: Theorem 2 is about (CL-00).
//
// A check says how many comparisons it made. A sample where a side is not a finite number —
// above all a K-exponential bound that is infinite because M0(r0) overflows a double, or zero
// because e^{−C3 t} underflows — is no comparison: it can neither hold nor fail, and is
// counted apart (not_compared). So "no violations" means something only with comparisons > 0.

#include <cmath>
#include <cstddef>
#include <string>

#include "cotrack/analysis/scenario_analysis.hpp"
#include "cotrack/sim/closed_loop.hpp"

namespace cotrack::analysis {

struct LyapunovRow {
  double t = 0, V0 = 0, V1 = 0, W1 = 0, W3 = 0, Omega = 0, norm = 0, kexp_bound = 0;
};

struct ClaimCheck {
  bool applies = false;
  std::string why_not;            ///< when it does not apply
  std::size_t comparisons = 0;    ///< samples where both sides were finite and were compared
  std::size_t not_compared = 0;   ///< samples where a side was not finite (no comparison)
  std::size_t violations = 0;     ///< failed comparisons, counted only where the claim applies
  double worst_margin = -HUGE_VAL;  ///< over the comparisons (−∞ if none): > 0 means violated
  double worst_at_s = 0.0;        ///< time of the worst margin
  /// The margin of the latest comparison (NaN before the first, or when the latest sample was
  /// no comparison): what a caller watching the run as it goes (`cotrack monitor`'s rule
  /// lyapunov) states as the broken comparison's two sides.
  double last_margin = NAN;

  /// The claim applies, was compared at least once, and never failed.
  bool held() const noexcept { return applies && comparisons > 0 && violations == 0; }
};

struct LyapunovChecks {
  ClaimCheck omega_nonincreasing;  ///< margin: max (Ω(t_{j+1}) − Ω(t_j) − tol)
  ClaimCheck v0_contraction;       ///< margin: max (V0(t_{k+m}) − ρ^{2m}V0(t_k) − tol)
  ClaimCheck kexp_bound;           ///< margin: max (norm/bound − 1)
  double rho = 0.0;
  std::size_t violations() const {
    return omega_nonincreasing.violations + v0_contraction.violations + kexp_bound.violations;
  }
  /// Comparisons made by the checks that apply.
  std::size_t comparisons() const {
    std::size_t n = 0;
    for (const ClaimCheck* c : {&omega_nonincreasing, &v0_contraction, &kexp_bound})
      if (c->applies) n += c->comparisons;
    return n;
  }
};

class LyapunovMonitor {
 public:
  /// `analysis` must have constants (all assumptions hold); throws std::invalid_argument if not.
  LyapunovMonitor(const Scenario& scenario, const ScenarioAnalysis& analysis);

  LyapunovRow add(const Sample& sample);
  const LyapunovChecks& checks() const noexcept { return checks_; }

 private:
  Law law_;
  double period_s_;
  LyapunovParameters params_;
  TimeFunction omega0_;
  double M0_, C3_, rho_;
  bool has_last_ = false;
  LyapunovRow last_;
  bool last_on_sample_ = false;
  double last_k_ = 0;
  LyapunovChecks checks_;
};

}  // namespace cotrack::analysis
