// expi(): the Taylor branch against long double, the library branch bit for bit.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cotrack/sim/unit_complex.hpp"
#include "support/ulps.hpp"

namespace cotrack {
namespace {

using testing::ulps;


TEST(UnitComplex, TaylorBranchIsWithinTwoUlpsOfLongDoubleOnAMillionSmallAngles) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  double worst_sin = 0, worst_cos = 0;
  for (int i = 0; i < 1000000; ++i) {
    const double a = i < 10 ? std::ldexp(1.0, -10 * i) : u(rng);  // also tiny angles
    const UnitComplex z = expi(a);
    worst_sin = std::max(worst_sin, ulps(z.im, std::sin(static_cast<long double>(a))));
    worst_cos = std::max(worst_cos, ulps(z.re, std::cos(static_cast<long double>(a))));
  }
  std::printf("expi on |a| <= 1/4: worst sin %.2f ulp, worst cos %.2f ulp\n", worst_sin, worst_cos);
  EXPECT_LE(worst_sin, 2.0);
  EXPECT_LE(worst_cos, 2.0);
  EXPECT_EQ(expi(0.0).re, 1.0);
  EXPECT_EQ(expi(0.0).im, 0.0);
}

TEST(UnitComplex, BeyondAQuarterItIsTheLibrarysSinAndCos) {
  for (double a : {0.2500001, -0.3, 1.0, -2.5, 100.0, 1e6}) {
    EXPECT_EQ(expi(a).re, std::cos(a)) << a;
    EXPECT_EQ(expi(a).im, std::sin(a)) << a;
  }
  EXPECT_TRUE(std::isnan(expi(NAN).re));
}

TEST(UnitComplex, ProductsAddAngles) {
  const UnitComplex a = expi(0.1), b = expi(-0.23), c = a * b, d = a * conj(a);
  const long double s = std::sin(-0.13L), co = std::cos(-0.13L);
  EXPECT_LE(ulps(c.im, s), 4.0);
  EXPECT_LE(ulps(c.re, co), 4.0);
  EXPECT_NEAR(d.re, 1.0, 2e-16);
  EXPECT_EQ(d.im, 0.0);
}

}  // namespace
}  // namespace cotrack
