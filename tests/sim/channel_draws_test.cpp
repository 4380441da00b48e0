// The channel's batched draws (sim/channel.hpp): the fleet engine's batches of normals and
// of Bernoulli losses equal the one-at-a-time draws bit for bit, and the three components of
// a robot's sensing noise are independent standard normals across robots and samples.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "cotrack/sim/channel.hpp"

namespace cotrack {
namespace {

TEST(ChannelNormals, BatchEqualsOneAtATime) {
  // Every batch length from 1 to 200 (tails of the 64-wide chunks and of the vector lanes),
  // at several samples and offsets: the bits of channel_normal, slow paths included.
  const ZigguratTable& table = ziggurat_table();
  std::vector<DrawKey> keys;
  for (int i = 0; i < 400; ++i) keys.push_back(noise_key(42, i));
  std::vector<double> batch(keys.size());
  int slow = 0;
  for (std::size_t n = 1; n <= 200; ++n)
    for (std::int64_t k : {0LL, 1LL, 77LL, 123456LL}) {
      const int which = static_cast<int>((n + static_cast<std::size_t>(k)) % 4);
      const std::size_t offset = n % 7;
      channel_normals(table, keys.data() + offset, k, which, batch.data(), n);
      for (std::size_t r = 0; r < n; ++r) {
        const double one = channel_normal(keys[offset + r], k, which);
        ASSERT_EQ(0, std::memcmp(&one, &batch[r], sizeof(double))) << n << " " << k << " " << r;
        const std::uint64_t bits = draw_bits(keys[offset + r], k, 1 + which);
        const auto layer = static_cast<unsigned>(bits & 0xFF);
        slow += !(static_cast<double>(bits >> 11) * 0x1.0p-53 * table.x[layer] < table.x[layer + 1]);
      }
    }
  EXPECT_GT(slow, 100);  // the slow paths were among them (1.5 % of 80 400 draws)
}

TEST(ChannelLoss, BatchDecidesAsTheChannel) {
  // bernoulli_delivered against Channel::transmit's u < p, for p at and around the edges
  // (0, 1, the ulp-sized thresholds) and for edge counts 1 … 300.
  std::vector<DrawKey> keys;
  for (int i = 0; i < 300; ++i) keys.push_back(draw_key(5, DrawStream::loss, edge_key(i, i + 1), 0));
  std::vector<std::uint64_t> mask(keys.size());
  for (double p : {0.0, 1e-300, 0x1.0p-53, 0.3, 0.5, 0.7, 1.0 - 0x1.0p-53, 1.0, 2.0}) {
    const std::uint64_t below = bernoulli_lost_below(p);
    for (std::int64_t k : {0LL, 3LL, 4096LL}) {
      const std::size_t n = 1 + static_cast<std::size_t>(k + static_cast<std::int64_t>(p * 1000)) % keys.size();
      bernoulli_delivered(keys.data(), k, below, mask.data(), n);
      for (std::size_t r = 0; r < n; ++r) {
        const bool delivered = !(channel_uniform(keys[r], k) < p);
        ASSERT_EQ(mask[r], delivered ? ~std::uint64_t{0} : 0) << p << " " << k << " " << r;
      }
    }
  }
  // And the count of a 30 % loss over many draws is 30 %.
  int lost = 0;
  for (std::int64_t k = 0; k < 1000; ++k) {
    bernoulli_delivered(keys.data(), k, bernoulli_lost_below(0.3), mask.data(), keys.size());
    for (std::uint64_t m : mask) lost += m == 0;
  }
  EXPECT_NEAR(lost / 300000.0, 0.3, 5 * std::sqrt(0.3 * 0.7 / 300000.0));
}

TEST(ChannelNormals, MeasuredPoseTakesNormalsZeroToTwo) {
  const SensingNoise noise{0.1, 0.2, 0.3};
  const Pose truth{1.0, -2.0, 0.5};
  for (std::int64_t k : {0LL, 5LL, 999LL}) {
    const DrawKey key = noise_key(9, 3);
    const Pose m = measured_pose(noise, key, k, truth);
    EXPECT_EQ(m.x, truth.x + 0.1 * channel_normal(key, k, 0));
    EXPECT_EQ(m.y, truth.y + 0.2 * channel_normal(key, k, 1));
    EXPECT_EQ(m.theta, truth.theta + 0.3 * channel_normal(key, k, 2));
    const Pose only_theta = measured_pose({0.0, 0.0, 0.3}, key, k, truth);
    EXPECT_EQ(only_theta.x, truth.x);
    EXPECT_EQ(only_theta.y, truth.y);
    EXPECT_EQ(only_theta.theta, m.theta);
  }
}

TEST(ChannelNormals, ComponentsAreIndependentStandardNormals) {
  // 1000 robots × 500 samples of (n_x, n_y, n_θ): each component's mean and variance, and the
  // correlations between components, between neighbouring robots and between consecutive
  // samples, all within 5 standard errors (mean 1/√N, variance √(2/N), correlation 1/√N).
  constexpr int robots = 1000, samples = 500;
  constexpr double n = static_cast<double>(robots) * samples;
  const double se = 1.0 / std::sqrt(n);
  double sum[3] = {}, sq[3] = {}, cross[3] = {}, next_robot = 0, next_sample = 0;
  std::vector<DrawKey> keys;
  for (int i = 0; i <= robots; ++i) keys.push_back(noise_key(2026, i));
  for (int i = 0; i < robots; ++i)
    for (std::int64_t k = 0; k < samples; ++k) {
      double z[3];
      for (int c = 0; c < 3; ++c) z[c] = channel_normal(keys[static_cast<std::size_t>(i)], k, c);
      for (int c = 0; c < 3; ++c) sum[c] += z[c], sq[c] += z[c] * z[c];
      cross[0] += z[0] * z[1], cross[1] += z[1] * z[2], cross[2] += z[0] * z[2];
      next_robot += z[0] * channel_normal(keys[static_cast<std::size_t>(i) + 1], k, 0);
      next_sample += z[2] * channel_normal(keys[static_cast<std::size_t>(i)], k + 1, 2);
    }
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(sum[c] / n, 0.0, 5 * se) << c;
    EXPECT_NEAR(sq[c] / n, 1.0, 5 * std::sqrt(2.0) * se) << c;
    EXPECT_NEAR(cross[c] / n, 0.0, 5 * se) << c;
  }
  EXPECT_NEAR(next_robot / n, 0.0, 5 * se);
  EXPECT_NEAR(next_sample / n, 0.0, 5 * se);
}

}  // namespace
}  // namespace cotrack
