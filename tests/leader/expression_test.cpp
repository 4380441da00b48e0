// Expressions of t: values, the joint evaluation of a pair, copies.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "cotrack/leader/expression.hpp"
#include "cotrack/leader/reference.hpp"

namespace cotrack {
namespace {

Expression expr(const char* text) { return Expression::of_time(text, {"test.yaml", 3, "leader.v"}); }

TEST(Expression, EvaluatesTheFormula) {
  const Expression v = expr("4 + 1/sqrt(100*t + 200)");
  EXPECT_DOUBLE_EQ(v(0.0), 4 + 1 / std::sqrt(200.0));
  EXPECT_DOUBLE_EQ(v(1.0), 4 + 1 / std::sqrt(300.0));
  EXPECT_DOUBLE_EQ(expr("0.8 + 0.4*sin(t)")(2.0), 0.8 + 0.4 * std::sin(2.0));
  EXPECT_DOUBLE_EQ(expr("2*pi")(5.0), 2 * M_PI);
}

TEST(ExpressionPair, GivesTheBitsOfEachExpressionAlone) {
  const char* pairs[][2] = {{"4 + 1/sqrt(100*t + 200)", "0.8 - 1/sqrt(400*t + 800)"},
                            {"4 + sin(0.5*t)", "0.8 + 0.4*sin(t)"},
                            {"min(t, 2) + 1", "max(1, t^2)"},  // commas inside calls
                            {"3", "t"}};
  for (const auto& p : pairs) {
    const Expression f = expr(p[0]), g = expr(p[1]);
    const ExpressionPair both(f, g);
    for (int k = 0; k <= 1000; ++k) {
      const double t = 0.0137 * k;
      const auto [a, b] = both(t);
      const double fa = f(t), gb = g(t);
      ASSERT_EQ(0, std::memcmp(&a, &fa, sizeof a)) << p[0] << " at t = " << t;
      ASSERT_EQ(0, std::memcmp(&b, &gb, sizeof b)) << p[1] << " at t = " << t;
    }
  }
}

TEST(ExpressionPair, CopiesAreIndependent) {
  const ExpressionPair a(expr("t"), expr("2*t"));
  ExpressionPair b = a;
  EXPECT_EQ(b(3.0).first, 3.0);
  EXPECT_EQ(a(5.0).second, 10.0);
  EXPECT_EQ(b(1.5).second, 3.0);
  ExpressionPair c = std::move(b);
  EXPECT_EQ(c(2.0).first, 2.0);
}

}  // namespace
}  // namespace cotrack
