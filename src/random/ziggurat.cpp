#include "cotrack/random/ziggurat.hpp"

#include <cmath>
#include <numbers>

#include "cotrack/random/splitmix.hpp"

namespace cotrack {

namespace {

ZigguratTable build() noexcept {
  ZigguratTable t;
  constexpr int n = ZigguratTable::layers;
  const double r = ZigguratTable::r;
  const double fr = std::exp(-0.5 * r * r);
  // V = r f(r) + ∫_r^∞ e^{−x²/2} dx, the tail being √(π/2) erfc(r/√2).
  t.v = r * fr + std::sqrt(0.5 * std::numbers::pi) * std::erfc(r / std::numbers::sqrt2);
  t.x[0] = t.v / fr;
  t.f[0] = 0.0;
  t.x[1] = r;
  t.f[1] = fr;
  for (int i = 1; i < n - 1; ++i) {
    t.f[i + 1] = t.f[i] + t.v / t.x[i];
    t.x[i + 1] = std::sqrt(-2.0 * std::log(t.f[i + 1]));
  }
  t.x[n] = 0.0;
  t.f[n] = 1.0;
  return t;
}

/// (0, 1]: the logarithms stay finite.
double open_unit(SplitMix64& rng) noexcept { return 1.0 - rng.uniform(); }

}  // namespace

const ZigguratTable& ziggurat_table() noexcept {
  static const ZigguratTable table = build();
  return table;
}

double ziggurat_normal_slow(const ZigguratTable& t, std::uint64_t bits) noexcept {
  const double r = ZigguratTable::r;
  SplitMix64 rng(bits);  // every further uniform: a pure function of the first 64 bits
  for (;;) {
    const auto i = static_cast<unsigned>(bits & 0xFF);
    const bool negative = (bits & 0x100) != 0;
    double x = static_cast<double>(bits >> 11) * 0x1.0p-53 * t.x[i];
    if (x < t.x[i + 1]) return negative ? -x : x;  // a new start's fast path
    if (i == 0) {  // the tail x > r
      for (;;) {
        const double a = -std::log(open_unit(rng)) / r;
        if (-2.0 * std::log(open_unit(rng)) > a * a) {
          x = r + a;
          return negative ? -x : x;
        }
      }
    }
    const double y = t.f[i] + open_unit(rng) * (t.f[i + 1] - t.f[i]);
    if (y < std::exp(-0.5 * x * x)) return negative ? -x : x;
    bits = rng.next();
  }
}

}  // namespace cotrack
