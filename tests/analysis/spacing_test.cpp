// Log spacing: the one grid of period scans and geometric sweeps.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cotrack/analysis/spacing.hpp"

namespace cotrack::analysis {
namespace {

TEST(LogSpaced, EndsOnTheGivenNumbersWithAConstantRatio) {
  // 0.7·(1.7/0.7) is not 1.7 in binary; the grid still ends on 1.7.
  ASSERT_NE(0.7 * (1.7 / 0.7), 1.7);
  const std::vector<double> v = log_spaced(0.7, 1.7, 9);
  ASSERT_EQ(v.size(), 9u);
  EXPECT_EQ(v.front(), 0.7);
  EXPECT_EQ(v.back(), 1.7);
  const double ratio = std::pow(1.7 / 0.7, 1.0 / 8);
  for (std::size_t k = 1; k < v.size(); ++k) EXPECT_NEAR(v[k] / v[k - 1], ratio, 1e-14) << k;
  // A falling grid works too, and one value is the first.
  const std::vector<double> down = log_spaced(2.0, 0.5, 3);
  EXPECT_EQ(down, (std::vector<double>{2.0, 1.0, 0.5}));
  EXPECT_EQ(log_spaced(0.3, 5.0, 1), (std::vector<double>{0.3}));
}

TEST(LogSpaced, RefusesWhatIsNotAGeometricGrid) {
  EXPECT_THROW(log_spaced(0.0, 1.0, 3), std::invalid_argument);
  EXPECT_THROW(log_spaced(1.0, -1.0, 3), std::invalid_argument);
  EXPECT_THROW(log_spaced(1.0, 2.0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace cotrack::analysis
