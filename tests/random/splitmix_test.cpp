// Random numbers: fixed streams, counter-based seeds that are pure functions of their ids,
// and the statistics of the standard normal draw.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "cotrack/random/splitmix.hpp"

namespace cotrack {
namespace {

constexpr int kDraws = 100000;

TEST(SplitMix64, StreamIsFixed) {
  // Platform-independent fingerprints: every seeded result in cotrack depends on them.
  SplitMix64 r(1);
  EXPECT_EQ(r.next(), 0x910A2DEC89025CC1ULL);
  EXPECT_EQ(derive_seed(1, 0), 0x45D77134B03E59C1ULL);
  EXPECT_EQ(derive_seed(1, 7), 0xBEC75900D34C1334ULL);
}

TEST(SplitMix64, DeriveSeedInTwoHalvesIsDeriveSeed) {
  // derive_seed as its header defines it, with SplitMix64 objects; the prefix/from split
  // (the channels' DrawKey) must give the same bits for any seed and stream.
  auto reference = [](std::uint64_t seed, std::uint64_t stream) {
    SplitMix64 a(seed ^ 0x6A09E667F3BCC909ULL);
    SplitMix64 b(a.next() + stream * 0xD1B54A32D192ED03ULL);
    b.next();
    return b.next();
  };
  SplitMix64 r(11);
  for (int n = 0; n < 10000; ++n) {
    const std::uint64_t seed = n < 3 ? static_cast<std::uint64_t>(n) : r.next();
    const std::uint64_t stream = n % 2 ? r.next() : static_cast<std::uint64_t>(n);
    ASSERT_EQ(derive_seed(seed, stream), reference(seed, stream)) << n;
    ASSERT_EQ(derive_seed_from(derive_seed_prefix(seed), stream), reference(seed, stream)) << n;
  }
}

TEST(SplitMix64, BelowStaysInRangeAndCoversIt) {
  SplitMix64 r(3);
  std::vector<int> count(7, 0);
  for (int n = 0; n < 7000; ++n) {
    const std::uint64_t v = r.below(7);
    ASSERT_LT(v, 7u);
    ++count[v];
  }
  for (int c : count) EXPECT_NEAR(c, 1000, 4 * std::sqrt(1000.0 * 6 / 7));  // binomial, 4 SE
  SplitMix64 one(4);
  EXPECT_EQ(one.below(1), 0u);
}

TEST(HashSeed, IsAPureFunctionOfItsIds) {
  EXPECT_EQ(hash_seed(1, 2, 3, 4), hash_seed(1, 2, 3, 4));
  // Every id matters, and so does its position.
  const std::uint64_t base = hash_seed(1, 2, 3, 4);
  EXPECT_NE(base, hash_seed(2, 2, 3, 4));
  EXPECT_NE(base, hash_seed(1, 3, 3, 4));
  EXPECT_NE(base, hash_seed(1, 2, 4, 4));
  EXPECT_NE(base, hash_seed(1, 2, 3, 5));
  EXPECT_NE(hash_seed(1, 2, 3, 4), hash_seed(1, 3, 2, 4));
  EXPECT_NE(hash_seed(1, 2, 3, 4), hash_seed(1, 2, 4, 3));
  // Draws made in any order (as by any number of threads) are the same bits.
  std::vector<double> forward, backward(1000);
  for (std::uint64_t k = 0; k < 1000; ++k) forward.push_back(SplitMix64(hash_seed(9, 1, 2, k)).uniform());
  for (std::uint64_t k = 1000; k-- > 0;) backward[k] = SplitMix64(hash_seed(9, 1, 2, k)).uniform();
  EXPECT_EQ(forward, backward);
}

TEST(HashSeed, NeighbouringIdsGiveDistinctSeeds) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t a = 0; a < 20; ++a)
    for (std::uint64_t b = 0; b < 20; ++b)
      for (std::uint64_t c = 0; c < 50; ++c) seen.insert(hash_seed(0, a, b, c));
  EXPECT_EQ(seen.size(), 20u * 20u * 50u);
}

TEST(HashSeed, StreamsOfDifferentIdsAreUncorrelated) {
  // The first uniform of streams (s, i, j, k) over k: each has mean 1/2, variance 1/12, and
  // the streams of the edges 1→2, 2→1 and 1→3 (and of another seed) are uncorrelated.
  const std::uint64_t ids[][3] = {{7, 1, 2}, {7, 2, 1}, {7, 1, 3}, {8, 1, 2}};
  std::vector<std::vector<double>> u(4, std::vector<double>(kDraws));
  for (std::size_t s = 0; s < 4; ++s)
    for (int k = 0; k < kDraws; ++k)
      u[s][static_cast<std::size_t>(k)] =
          SplitMix64(hash_seed(ids[s][0], ids[s][1], ids[s][2], static_cast<std::uint64_t>(k))).uniform();
  const double se_mean = std::sqrt(1.0 / 12 / kDraws);
  for (std::size_t s = 0; s < 4; ++s) {
    double m = 0;
    for (double x : u[s]) m += x;
    EXPECT_NEAR(m / kDraws, 0.5, 4 * se_mean) << s;
  }
  // Correlation of independent uniforms: mean 0, standard error 1/√n.
  for (std::size_t s = 1; s < 4; ++s) {
    double c = 0;
    for (int k = 0; k < kDraws; ++k)
      c += (u[0][static_cast<std::size_t>(k)] - 0.5) * (u[s][static_cast<std::size_t>(k)] - 0.5);
    EXPECT_NEAR(12.0 * c / kDraws, 0.0, 4.0 / std::sqrt(kDraws)) << s;
  }
}

TEST(StandardNormal, ConsumesTwoUniformsAndIsDeterministic) {
  SplitMix64 a(5), b(5), c(5);
  const double z = standard_normal(a);
  EXPECT_EQ(z, standard_normal(b));
  c.next(), c.next();
  EXPECT_EQ(a.next(), c.next());
  EXPECT_TRUE(std::isfinite(z));
}

TEST(StandardNormal, HasMeanZeroVarianceOneAndTheNormalShape) {
  SplitMix64 r(11);
  double s1 = 0, s2 = 0, s4 = 0;
  int within_one = 0;
  for (int n = 0; n < kDraws; ++n) {
    const double z = standard_normal(r);
    ASSERT_TRUE(std::isfinite(z));
    s1 += z, s2 += z * z, s4 += z * z * z * z;
    within_one += std::abs(z) < 1.0;
  }
  const double mean = s1 / kDraws, var = s2 / kDraws - mean * mean;
  // Standard errors over n draws: mean 1/√n, variance √(2/n), fourth moment √(96/n),
  // P(|z| < 1) = 0.682689 with √(p(1−p)/n).
  EXPECT_NEAR(mean, 0.0, 4 / std::sqrt(kDraws));
  EXPECT_NEAR(var, 1.0, 4 * std::sqrt(2.0 / kDraws));
  EXPECT_NEAR(s4 / kDraws, 3.0, 4 * std::sqrt(96.0 / kDraws));
  const double p = 0.682689492137;
  EXPECT_NEAR(static_cast<double>(within_one) / kDraws, p, 4 * std::sqrt(p * (1 - p) / kDraws));
}

}  // namespace
}  // namespace cotrack
