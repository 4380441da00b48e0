#pragma once
// e^{iα} = cos α + i sin α, and the products of such rotations, for the fleet engine.
//
// The engine turns a robot's heading by small angles many times per interval: by
// Δω_i·(c_n − 1/2)·h to reach each quadrature node, by the leader's heading increments
// θ_0(t_k + c_n h) − θ_0(t_k). Those angles are of the order of ω·T0, a few hundredths of a
// radian. For |α| ≤ 1/4 expi() sums the Taylor series
//
//     sin α = α − α³/3! + α⁵/5! − … − α¹¹/11!,     cos α = 1 − α²/2! + α⁴/4! − … + α¹²/12!,
//
// whose first omitted terms, α¹³/13! relative to α and α¹⁴/14!, are below 1e-17 there, so
// the result is within rounding of the true value (tests/sim/unit_complex_test.cpp checks
// 2 ulp against long double on 10⁶ arguments). That costs a few multiply-adds where the C
// library's general sin and cos, with their argument reduction, cost about six times as
// much. Beyond 1/4, expi() calls std::cos and std::sin.

#include <cmath>

namespace cotrack {

struct UnitComplex {
  double re = 1.0;  ///< cos α
  double im = 0.0;  ///< sin α
};

inline UnitComplex operator*(const UnitComplex& a, const UnitComplex& b) noexcept {
  return {a.re * b.re - a.im * b.im, a.im * b.re + a.re * b.im};
}

inline UnitComplex conj(const UnitComplex& a) noexcept { return {a.re, -a.im}; }

/// The Taylor sums alone, branch-free (so loops over many angles vectorise); exact to
/// rounding for |α| ≤ 1/4 only.
inline UnitComplex expi_taylor(double alpha) noexcept {
  const double a2 = alpha * alpha;
  const double s = alpha * (1.0 + a2 * (-1.0 / 6 + a2 * (1.0 / 120 + a2 * (-1.0 / 5040 + a2 * (1.0 / 362880 + a2 * (-1.0 / 39916800))))));
  const double c = 1.0 + a2 * (-1.0 / 2 + a2 * (1.0 / 24 + a2 * (-1.0 / 720 + a2 * (1.0 / 40320 + a2 * (-1.0 / 3628800 + a2 * (1.0 / 479001600))))));
  return {c, s};
}

/// e^{iα}: Taylor series for |α| ≤ 1/4, std::cos / std::sin beyond.
inline UnitComplex expi(double alpha) noexcept {
  if (!(std::fabs(alpha) <= 0.25)) return {std::cos(alpha), std::sin(alpha)};
  return expi_taylor(alpha);
}

}  // namespace cotrack
