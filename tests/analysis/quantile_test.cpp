// The one quantile (analysis/quantile.hpp): hand-computed order statistics and interpolations,
// NaN for an empty sample, infinities and NaN entries by the stated rule.

#include "cotrack/analysis/quantile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace cotrack {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
const double nan = std::nan("");

TEST(Quantile, AnEmptySampleHasNone) {
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
  EXPECT_TRUE(std::isnan(quantile({}, 0.0)));
}

TEST(Quantile, OrderStatisticsOfAnUnsortedSample) {
  const std::vector<double> v{3.0, 1.0, 2.0};  // sorted: 1 2 3, positions p·2
  EXPECT_EQ(quantile(v, 0.0), 1.0);
  EXPECT_EQ(quantile(v, 0.5), 2.0);
  EXPECT_EQ(quantile(v, 1.0), 3.0);
  EXPECT_EQ(quantile({7.5}, 0.99), 7.5);  // one value: every quantile is it
}

TEST(Quantile, LinearBetweenOrderStatistics) {
  // 10 20 30 40: p = 0.5 at position 1.5, halfway from 20 to 30; p = 0.25 at 0.75.
  EXPECT_EQ(quantile({40.0, 10.0, 30.0, 20.0}, 0.5), 25.0);
  EXPECT_EQ(quantile({40.0, 10.0, 30.0, 20.0}, 0.25), 17.5);
  // 0 1 2 … 100 (101 values): p = 0.99 at position 99, the value 99 itself.
  std::vector<double> hundred;
  for (int i = 100; i >= 0; --i) hundred.push_back(i);
  EXPECT_EQ(quantile(hundred, 0.99), 99.0);
  // 1 and 2 at p = 0.99: 1 + 0.99·(2 − 1), the products as written.
  EXPECT_EQ(quantile({2.0, 1.0}, 0.99), 1.0 + 0.99 * 1.0);
}

TEST(Quantile, InfinitiesAreKept) {
  EXPECT_EQ(quantile({inf, inf, inf}, 0.5), inf);  // not inf − inf
  EXPECT_EQ(quantile({1.0, 2.0, inf}, 0.5), 2.0);  // on an order statistic: not 0·∞
  EXPECT_EQ(quantile({1.0, inf}, 0.5), inf);
  EXPECT_EQ(quantile({-inf, 1.0}, 0.5), -inf);
  EXPECT_TRUE(std::isnan(quantile({-inf, inf}, 0.5)));
}

TEST(Quantile, NanOrdersAfterEveryNumber) {
  // A run that never settles (NaN) ranks after all that do, +∞ included.
  EXPECT_EQ(quantile({nan, 1.0, 2.0}, 0.0), 1.0);
  EXPECT_EQ(quantile({nan, 2.0, 1.0}, 0.5), 2.0);
  EXPECT_TRUE(std::isnan(quantile({nan, 1.0, 2.0}, 1.0)));
  EXPECT_TRUE(std::isnan(quantile({1.0, nan}, 0.5)));
  EXPECT_EQ(quantile({nan, inf, 3.0}, 0.5), inf);
  EXPECT_TRUE(std::isnan(quantile({nan, nan, 5.0}, 0.5)));
}

}  // namespace
}  // namespace cotrack
