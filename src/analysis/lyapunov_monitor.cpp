#include "cotrack/analysis/lyapunov_monitor.hpp"

#include <cmath>
#include <stdexcept>

namespace cotrack::analysis {
namespace {
constexpr double kRelTol = 1e-9;
constexpr double kAbsTol = 1e-12;
}  // namespace

LyapunovMonitor::LyapunovMonitor(const Scenario& s, const ScenarioAnalysis& a)
    : law_(s.controller.law), period_s_(s.controller.period_s) {
  if (!a.constants || !a.kexp || !a.sampling)
    throw std::invalid_argument("Lyapunov functions need every assumption to hold");
  params_ = lyapunov_parameters(a);
  // Called at t >= 0 only: φ's extension before t = 0 is params_.phi's (repeat_first_window).
  omega0_ = [w = s.leader.omega0_expression()](double t) { return w(t); };
  M0_ = a.kexp->M0;
  C3_ = a.kexp->C3;
  rho_ = a.sampling->rho;
  checks_.rho = rho_;
  const bool continuous = law_ == Law::continuous;
  checks_.omega_nonincreasing.applies = continuous;
  if (!continuous) checks_.omega_nonincreasing.why_not = "(der-omega) is proven for the continuous law";
  checks_.v0_contraction.applies = law_ == Law::sampled && period_s_ < a.sampling->T1_star;
  if (law_ != Law::sampled) checks_.v0_contraction.why_not = "(sp-rho) is proven for the sampled law";
  else if (!checks_.v0_contraction.applies) checks_.v0_contraction.why_not = "T0 ≥ T1*";
  checks_.kexp_bound.applies = continuous;
  if (!continuous) checks_.kexp_bound.why_not = "Theorem 2 is proven for the continuous law (margin reported)";
}

LyapunovRow LyapunovMonitor::add(const Sample& sample) {
  const ErrorVectors e = error_vectors(sample.shifted_poses);
  const LyapunovValues v = lyapunov_values(sample.t, e.xbar, e.ybar, e.thetabar, params_, omega0_);
  LyapunovRow row{sample.t, v.V0, v.V1, v.W1, v.W3, v.Omega, e.norm(), M0_ * std::exp(-C3_ * sample.t)};

  // Margins are tracked for every check (informative where a claim is not proven);
  // violations are counted only where the paper proves the claim. A margin that is not
  // finite (a side was not) is no comparison.
  auto update = [](ClaimCheck& c, double margin, double t) {
    c.last_margin = NAN;
    if (!std::isfinite(margin)) {
      ++c.not_compared;
      return;
    }
    c.last_margin = margin;
    ++c.comparisons;
    if (c.applies && margin > 0) ++c.violations;
    if (margin > c.worst_margin) c.worst_margin = margin, c.worst_at_s = t;
  };
  const double k = sample.t / period_s_;
  const bool on_sample = law_ != Law::continuous && std::abs(k - std::round(k)) < 1e-9 * std::max(1.0, k);
  if (has_last_) {
    update(checks_.omega_nonincreasing,
           row.Omega - last_.Omega - (kRelTol * std::abs(last_.Omega) + kAbsTol), row.t);
    if (checks_.v0_contraction.applies && on_sample && last_on_sample_) {
      const double m = std::round(k) - last_k_;
      update(checks_.v0_contraction,
             row.V0 - std::pow(rho_, 2 * m) * last_.V0 - (kRelTol * last_.V0 + kAbsTol), row.t);
    }
  }
  // norm ≤ bound ⇔ norm/bound − 1 ≤ 0. An infinite bound (M0 overflowed) would hold for any
  // norm and a zero one (e^{−C3 t} underflowed) fail for any: neither says anything.
  const bool bound_finite = std::isfinite(row.kexp_bound) && row.kexp_bound > 0;
  update(checks_.kexp_bound, bound_finite ? row.norm / row.kexp_bound - 1.0 : HUGE_VAL, row.t);
  has_last_ = true;
  last_ = row;
  last_on_sample_ = on_sample;
  last_k_ = std::round(k);
  return row;
}

}  // namespace cotrack::analysis
