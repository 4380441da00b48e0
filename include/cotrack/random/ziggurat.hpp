#pragma once
// Standard normals from 64 random bits by the ziggurat method (Marsaglia and Tsang 2000,
// "The ziggurat method for generating random variables", J. Stat. Softw. 5(8)), 256 layers.
//
// The right half of the density, f(x) = exp(−x²/2) for x ≥ 0 (unnormalised), is covered by
// 256 layers of equal area V:
// - layer 0, the base: [0, r] × [0, f(r)] and the tail x > r, V = r f(r) + ∫_r^∞ f(x) dx,
//   taken as a rectangle of width x_0 = V / f(r);
// - layer i = 1 … 255: [0, x_i] × [f(x_i), f(x_{i+1})], with x_1 = r and
//   f(x_{i+1}) = f(x_i) + V / x_i, x_256 = 0 (f = 1). r = 3.6541528853610088 makes the top
//   layer's area V to within 1e-15 (ZigguratTable.LayersHaveEqualAreas).
// One draw of 64 bits b gives
//   i = b mod 256 (the layer), s = bit 8 of b (the sign), u = ⌊b / 2^11⌋ · 2^−53 ∈ [0, 1), x = u x_i:
// - x < x_{i+1}: every point of the layer above x lies under f; the normal is ±x (98.5 % of
//   draws: a multiply and a compare, no libm call);
// - i = 0 and x ≥ r: a tail draw, r + a with a = −ln(u_1) / r, kept when −2 ln u_2 > a²
//   (a drawn again otherwise: the tail's density ∝ e^{−r a} e^{−a²/2});
// - otherwise x lies in the layer's wedge: y = f(x_i) + u_2 (f(x_{i+1}) − f(x_i)) is uniform
//   over the layer's height, x is kept when y < f(x), else the whole draw starts again.
// The slow paths' uniforms u_1, u_2 ∈ (0, 1] and the bits of a new start are the outputs of
// SplitMix64 seeded with b: the normal is a pure function of b, whoever draws it and in
// whatever order. The fast path is inline; the slow ones (1.5 % of draws) call std::log and
// std::exp. The largest |normal| is r + ln(2^53) / r ≈ 13.7.

#include <cstdint>

namespace cotrack {

/// The layers' right ends x_i and heights f(x_i), i = 0 … 256 (x_256 = 0, f_0 = 0).
struct ZigguratTable {
  static constexpr int layers = 256;
  static constexpr double r = 3.6541528853610088;
  double v = 0.0;  ///< V, the area of every layer
  double x[layers + 1] = {};
  double f[layers + 1] = {};
};

/// The table, built once (std::exp, std::log, std::sqrt, std::erfc).
const ZigguratTable& ziggurat_table() noexcept;

/// The draws that miss the fast path (see the header): out of line.
double ziggurat_normal_slow(const ZigguratTable& t, std::uint64_t bits) noexcept;

/// The standard normal of the 64 random bits `bits`.
inline double ziggurat_normal(const ZigguratTable& t, std::uint64_t bits) noexcept {
  const auto i = static_cast<unsigned>(bits & 0xFF);
  const double x = static_cast<double>(bits >> 11) * 0x1.0p-53 * t.x[i];
  if (x < t.x[i + 1]) [[likely]]
    return (bits & 0x100) ? -x : x;
  return ziggurat_normal_slow(t, bits);
}
inline double ziggurat_normal(std::uint64_t bits) noexcept { return ziggurat_normal(ziggurat_table(), bits); }

}  // namespace cotrack
