// The ziggurat's table and the statistics of its normals: moments, a Kolmogorov–Smirnov
// test against Φ, the tails, and every path of the algorithm.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "cotrack/random/splitmix.hpp"
#include "cotrack/random/ziggurat.hpp"

namespace cotrack {
namespace {

double phi(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

TEST(ZigguratTable, LayersHaveEqualAreas) {
  const ZigguratTable& t = ziggurat_table();
  const double r = ZigguratTable::r;
  // V = r f(r) + the tail beyond r: the base (as a rectangle of width x_0) has area V.
  EXPECT_NEAR(t.x[0] * t.f[1], t.v, 1e-17);
  EXPECT_EQ(t.x[1], r);
  EXPECT_NEAR(t.v, 0.00492867323399, 1e-13);  // Marsaglia and Tsang's value for 256 layers
  for (int i = 1; i < ZigguratTable::layers; ++i) {
    EXPECT_LT(t.x[i + 1], t.x[i]) << i;
    EXPECT_NEAR(t.f[i], std::exp(-0.5 * t.x[i] * t.x[i]), 1e-15) << i;  // on the curve
    EXPECT_NEAR(t.x[i] * (t.f[i + 1] - t.f[i]), t.v, 1e-15) << i;       // area V (the top one: r's choice)
  }
  EXPECT_EQ(t.x[ZigguratTable::layers], 0.0);
  EXPECT_EQ(t.f[ZigguratTable::layers], 1.0);
}

// n normals from consecutive SplitMix64 outputs.
std::vector<double> draws(std::uint64_t seed, int n) {
  SplitMix64 rng(seed);
  std::vector<double> z(static_cast<std::size_t>(n));
  for (double& v : z) v = ziggurat_normal(rng.next());
  return z;
}

TEST(ZigguratNormal, MomentsAreTheStandardNormals) {
  // 10^6 draws; each tolerance is 5 standard errors of the estimate (a correct generator
  // fails one with probability below 1e-6): mean √(1/N), variance √(2/N), skewness √(6/N),
  // excess kurtosis √(24/N).
  constexpr int n = 1000000;
  const std::vector<double> z = draws(1, n);
  double m1 = 0, m2 = 0, m3 = 0, m4 = 0;
  for (double v : z) m1 += v;
  m1 /= n;
  for (double v : z) {
    const double d = v - m1;
    m2 += d * d, m3 += d * d * d, m4 += d * d * d * d;
  }
  m2 /= n, m3 /= n, m4 /= n;
  const double se = 1.0 / std::sqrt(static_cast<double>(n));
  EXPECT_NEAR(m1, 0.0, 5 * se);
  EXPECT_NEAR(m2, 1.0, 5 * std::sqrt(2.0) * se);
  EXPECT_NEAR(m3 / std::pow(m2, 1.5), 0.0, 5 * std::sqrt(6.0) * se);
  EXPECT_NEAR(m4 / (m2 * m2) - 3.0, 0.0, 5 * std::sqrt(24.0) * se);
}

TEST(ZigguratNormal, KolmogorovSmirnovAgainstPhi) {
  // D_N = sup |F_N − Φ|; √N D_N exceeds 1.95 with probability 0.001 (Kolmogorov's limit).
  for (std::uint64_t seed : {2ULL, 3ULL}) {
    constexpr int n = 1000000;
    std::vector<double> z = draws(seed, n);
    std::sort(z.begin(), z.end());
    double d = 0.0;
    for (int i = 0; i < n; ++i) {
      const double f = phi(z[static_cast<std::size_t>(i)]);
      d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
    }
    std::printf("seed %llu: sqrt(N) D_N = %.3f\n", static_cast<unsigned long long>(seed), std::sqrt(n) * d);
    EXPECT_LT(std::sqrt(static_cast<double>(n)) * d, 1.95) << seed;
  }
}

TEST(ZigguratNormal, TailsHaveTheirProbabilities) {
  // P(|Z| > a) for a = 2, 3, r (the tail path), 4.5, each within 5 binomial standard
  // deviations, over 4·10^6 draws; and the signs balance.
  constexpr int n = 4000000;
  const std::vector<double> z = draws(4, n);
  for (double a : {2.0, 3.0, ZigguratTable::r, 4.5}) {
    const double p = std::erfc(a / std::numbers::sqrt2);
    const auto count = std::count_if(z.begin(), z.end(), [a](double v) { return std::fabs(v) > a; });
    const double expected = p * n, sd = std::sqrt(n * p * (1 - p));
    EXPECT_NEAR(static_cast<double>(count), expected, 5 * sd) << a;
  }
  const auto negative = std::count_if(z.begin(), z.end(), [](double v) { return v < 0; });
  EXPECT_NEAR(static_cast<double>(negative), n / 2.0, 5 * std::sqrt(n / 4.0));
}

TEST(ZigguratNormal, EveryPathIsAPureFunctionOfTheBits) {
  const ZigguratTable& t = ziggurat_table();
  // Fast path: layer 3, u = 1/2, sign bit set: −x_3 / 2 exactly.
  const std::uint64_t half = std::uint64_t{1} << 63;
  EXPECT_EQ(ziggurat_normal(half | 0x100 | 3), -0.5 * t.x[3]);
  // Layer 0 with u near 1: x ≥ r, the tail: beyond r, the same number every time.
  const std::uint64_t tail = ~std::uint64_t{0} & ~std::uint64_t{0x1FF};
  const double z = ziggurat_normal(tail);
  EXPECT_GT(z, ZigguratTable::r);
  EXPECT_EQ(z, ziggurat_normal(tail));
  EXPECT_LT(ziggurat_normal(tail | 0x100), -ZigguratTable::r);
  // The top layer has no fast part (x_256 = 0): every draw of it takes the wedge test.
  for (std::uint64_t hi = 1; hi < 200; ++hi) {
    const std::uint64_t bits = (hi << 56) | 0xFF;
    const double w = ziggurat_normal(bits);
    EXPECT_TRUE(std::isfinite(w));
    EXPECT_EQ(w, ziggurat_normal_slow(t, bits));
  }
}

}  // namespace
}  // namespace cotrack
