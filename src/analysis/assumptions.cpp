#include "cotrack/analysis/assumptions.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace cotrack::analysis {
namespace {

struct Extremum {
  double value = -std::numeric_limits<double>::infinity();
  double at = 0.0;
  bool finite = true;  ///< every sample was finite
};

// max of f on [lo, hi]: uniform samples (endpoints included), then Brent's method on the
// bracket [t_{i−1}, t_{i+1}] of the `refine` largest sampled local maxima.
Extremum maximise(const std::function<double(double)>& f, double lo, double hi,
                  std::size_t samples, std::size_t refine) {
  samples = std::max<std::size_t>(samples, 2);
  Extremum best;
  if (!(hi > lo)) {  // a single point
    const double v = f(lo);
    best.finite = std::isfinite(v);
    best.value = v;
    best.at = lo;
    return best;
  }
  std::vector<double> t(samples), v(samples);
  const double h = (hi - lo) / static_cast<double>(samples - 1);
  for (std::size_t i = 0; i < samples; ++i) {
    t[i] = i + 1 == samples ? hi : lo + h * static_cast<double>(i);
    v[i] = f(t[i]);
    if (!std::isfinite(v[i])) best.finite = false;
    if (v[i] > best.value) {
      best.value = v[i];
      best.at = t[i];
    }
  }
  if (!best.finite) return best;
  // Sampled local maxima (endpoints included; on a plateau every sample qualifies and
  // the `refine` cap below bounds the work).
  std::vector<std::size_t> peaks;
  for (std::size_t i = 0; i < samples; ++i) {
    const bool left = i == 0 || v[i] >= v[i - 1];
    const bool right = i + 1 == samples || v[i] >= v[i + 1];
    if (left && right) peaks.push_back(i);
  }
  std::sort(peaks.begin(), peaks.end(), [&](std::size_t a, std::size_t b) { return v[a] > v[b]; });
  if (peaks.size() > refine) peaks.resize(refine);
  const int bits = std::numeric_limits<double>::digits;  // Brent caps this at half
  for (std::size_t i : peaks) {
    const double a = t[i == 0 ? 0 : i - 1];
    const double b = t[i + 1 == samples ? i : i + 1];
    std::uintmax_t iterations = 200;
    const auto r = boost::math::tools::brent_find_minima([&](double x) { return -f(x); }, a, b,
                                                         bits, iterations);
    const double value = -r.second;
    if (std::isfinite(value) && value > best.value) {
      best.value = value;
      best.at = r.first;
    }
  }
  return best;
}

void check_horizon(double horizon, const char* who) {
  if (!(std::isfinite(horizon) && horizon >= 0.0))
    throw std::invalid_argument(std::string(who) + ": horizon must be finite and >= 0");
}

}  // namespace

OmegaBarCheck omega_bar(const TimeFunction& omega0, const TimeFunction& omega0_dot,
                        double horizon, const SupOptions& options) {
  check_horizon(horizon, "omega_bar");
  OmegaBarCheck r;
  r.horizon = horizon;
  const Extremum w = maximise([&](double t) { return std::abs(omega0(t)); }, 0.0, horizon,
                              options.samples, options.refine);
  const Extremum wd = maximise([&](double t) { return std::abs(omega0_dot(t)); }, 0.0, horizon,
                               options.samples, options.refine);
  r.sup_omega0 = w.value;
  r.t_sup_omega0 = w.at;
  r.sup_omega0_dot = wd.value;
  r.t_sup_omega0_dot = wd.at;
  r.value = std::max(w.value, wd.value);
  if (!w.finite || !wd.finite) {
    r.pass = false;
    r.value = std::numeric_limits<double>::quiet_NaN();
    r.note = fmt::format(
        "Assumption 2 (bounds) fails on [0, {:g}] s: omega0 or its derivative is not finite "
        "somewhere on the horizon",
        horizon);
    return r;
  }
  r.pass = r.value > 0.0;
  r.note = fmt::format(
      "omega_bar = {:.10g} = max(sup|omega0| = {:.10g} at t = {:.6g} s, sup|d omega0/dt| = "
      "{:.10g} at t = {:.6g} s), measured on [0, {:g}] s ({} samples + Brent refinement); "
      "Assumption 2 asks for all t >= 0, which a finite horizon cannot prove{}",
      r.value, r.sup_omega0, r.t_sup_omega0, r.sup_omega0_dot, r.t_sup_omega0_dot, horizon,
      options.samples, r.pass ? "" : "; omega_bar = 0: the leader never turns (no PE)");
  return r;
}

double default_pe_window(double omega_bar) {
  if (!(std::isfinite(omega_bar) && omega_bar > 0.0))
    throw std::invalid_argument("default_pe_window: omega_bar must be positive and finite");
  return 2.0 * std::numbers::pi / omega_bar;
}

double pe_window_integral(const TimeFunction& omega0, double t, double T,
                          const PEOptions& options) {
  double error = 0.0;
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(
      [&](double tau) {
        const double w = omega0(tau);
        return w * w;
      },
      t, t + T, options.max_depth, options.tolerance, &error);
}

PECheck pe(const TimeFunction& omega0, double T, double horizon, const PEOptions& options) {
  check_horizon(horizon, "pe");
  if (!(std::isfinite(T) && T > 0.0)) throw std::invalid_argument("pe: T must be positive");
  PECheck r;
  r.T = T;
  r.horizon = horizon;
  if (T > horizon) {
    r.value = std::numeric_limits<double>::quiet_NaN();
    r.note = fmt::format("PE not measurable: the window T = {:g} s exceeds the horizon {:g} s",
                         T, horizon);
    return r;
  }
  const auto F = [&](double t) { return pe_window_integral(omega0, t, T, options); };
  // inf F = −max(−F); also track max F for the noise threshold.
  const Extremum neg = maximise([&](double t) { return -F(t); }, 0.0, horizon - T,
                                options.samples, options.refine);
  if (!neg.finite) {
    r.value = std::numeric_limits<double>::quiet_NaN();
    r.note = fmt::format("PE fails: omega0^2 is not integrable on some window of [0, {:g}] s",
                         horizon);
    return r;
  }
  r.value = -neg.value;
  r.t_inf = neg.at;
  const Extremum top = maximise(F, 0.0, horizon - T, std::min<std::size_t>(options.samples, 201), 0);
  r.pass = r.value > 1e-12 * top.value && r.value > 0.0;
  r.note = fmt::format(
      "mu = {:.10g} = min over t in [0, {:g}] s of the integral of omega0^2 over [t, t + {:.6g}] "
      "(attained at t = {:.6g} s; {} samples + Brent refinement, Gauss-Kronrod 31); {}; "
      "Assumption 2 asks for all t >= 0, which a finite horizon cannot prove",
      r.value, horizon - T, T, r.t_inf, options.samples,
      r.pass ? "omega0 is persistently exciting on the horizon"
             : "NOT persistently exciting with this window");
  return r;
}

MCheck M(std::span<const std::array<double, 2>> positions) {
  MCheck r;
  if (positions.empty()) {
    r.value = std::numeric_limits<double>::quiet_NaN();
    r.note = "Assumption 1 not measurable: no leader positions given";
    return r;
  }
  r.value = 0.0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    const double x = positions[k][0], y = positions[k][1];
    if (!std::isfinite(x) || !std::isfinite(y)) {
      r.value = std::numeric_limits<double>::quiet_NaN();
      r.index = k;
      r.note = fmt::format("Assumption 1 fails: leader position sample {} is not finite", k);
      return r;
    }
    const double m = std::max(std::abs(x), std::abs(y));
    if (m > r.value) {
      r.value = m;
      r.index = k;
    }
  }
  r.pass = true;
  r.note = fmt::format(
      "M = {:.10g} = max(|x0|, |y0|) over {} sampled leader positions (attained at sample {}); "
      "Assumption 1 asks for all t >= 0, which samples on a finite horizon cannot prove",
      r.value, positions.size(), r.index);
  return r;
}

}  // namespace cotrack::analysis
