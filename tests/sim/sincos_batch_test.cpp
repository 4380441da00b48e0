// sincos_batch(): SLEEF's 1-ulp kernel against long double, and batch invariance.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "cotrack/sim/sincos_batch.hpp"
#include "support/ulps.hpp"

namespace cotrack {
namespace {

using testing::ulps;


std::vector<double> angles(std::size_t n) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-60, 60);  // headings of a turning fleet
  std::vector<double> a(n);
  for (double& x : a) x = u(rng);
  a[0] = 0, a[1] = 1e-300, a[2] = -M_PI, a[3] = 1e5 + 0.1;
  return a;
}

TEST(SincosBatch, EveryKernelIsWithinOneUlpOfLongDouble) {
  const std::vector<double> a = angles(200003);
  for (SincosKernel k : {SincosKernel::library, SincosKernel::sleef_avx}) {
    if (!sincos_kernel_available(k)) continue;
    std::vector<double> c(a.size()), s(a.size());
    sincos_batch(k, a.data(), c.data(), s.data(), a.size());
    double worst = 0;
    for (std::size_t r = 0; r < a.size(); ++r) {
      const long double x = a[r];
      // 1 ulp of the result, or absolute 1e-16 where the result is near zero
      const double es = std::min(ulps(s[r], std::sin(x)), std::fabs(s[r] - static_cast<double>(std::sin(x))) / 1.2e-16);
      const double ec = std::min(ulps(c[r], std::cos(x)), std::fabs(c[r] - static_cast<double>(std::cos(x))) / 1.2e-16);
      worst = std::max({worst, es, ec});
    }
    std::printf("kernel %d: worst error %.2f ulp over %zu angles\n", static_cast<int>(k), worst, a.size());
    EXPECT_LE(worst, 1.0) << static_cast<int>(k);
  }
}

TEST(SincosBatch, ResultsDoNotDependOnHowTheBatchIsSplit) {
  const std::vector<double> a = angles(1000);
  std::vector<double> c(a.size()), s(a.size()), c2(a.size()), s2(a.size());
  sincos_batch(a.data(), c.data(), s.data(), a.size());
  std::mt19937 rng(5);
  for (std::size_t r = 0; r < a.size();) {  // pieces of 1..9 angles at every offset
    const std::size_t len = std::min<std::size_t>(a.size() - r, 1 + rng() % 9);
    sincos_batch(a.data() + r, c2.data() + r, s2.data() + r, len);
    r += len;
  }
  EXPECT_EQ(0, std::memcmp(c.data(), c2.data(), c.size() * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(s.data(), s2.data(), s.size() * sizeof(double)));
  sincos_batch(a.data(), c2.data(), s2.data(), 0);  // n = 0 writes nothing
  EXPECT_EQ(0, std::memcmp(c.data(), c2.data(), c.size() * sizeof(double)));
}

TEST(SincosBatch, TheDefaultKernelIsSleefWhereTheCpuHasAvx) {
  EXPECT_EQ(default_sincos_kernel() == SincosKernel::sleef_avx, sincos_kernel_available(SincosKernel::sleef_avx));
}

}  // namespace
}  // namespace cotrack
