#pragma once
// Scalar expressions of time, such as the leader's v0(t) and ω0(t) of (re-01).
//
// Parsed once by muparser (Debian's libmuparser) with the variable `t` and the
// constants `pi` and `e`; evaluated many times. A parse error, an unknown name or a
// value that is not finite is reported as an InputError naming where the text came from.
//
// An Expression is cheap to evaluate but not safe to evaluate from two threads at
// once (muparser keeps a scratch stack); copy it per thread — copies are independent.

#include <memory>
#include <string>
#include <utility>

#include "cotrack/error.hpp"

namespace cotrack {

class Expression {
 public:
  /// Parses `text` as a function of t. Throws InputError at `where` if it does not parse,
  /// uses a name other than t, pi, e and muparser's functions, or is not finite at t = 0.
  static Expression of_time(const std::string& text, const SourceLocation& where);

  Expression(const Expression& other);
  Expression& operator=(const Expression& other);
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

  /// f(t).
  double operator()(double t) const;
  /// df/dt by muparser's numerical differentiation (central differences of order 4).
  double derivative(double t) const;

  const std::string& text() const noexcept { return text_; }
  const SourceLocation& where() const noexcept { return where_; }

 private:
  struct Impl;
  Expression(std::string text, SourceLocation where);
  std::string text_;
  SourceLocation where_;
  std::unique_ptr<Impl> impl_;
};

/// Two functions of t that are always needed at the same instants (the leader's v0 and ω0),
/// evaluated in one muparser pass over "(f), (g)": one call instead of two, and one parser
/// to build. The values are those of the two Expressions, bit for bit. Not safe to
/// evaluate from two threads at once either; copy it per thread.
class ExpressionPair {
 public:
  ExpressionPair(const Expression& first, const Expression& second);
  ExpressionPair(const ExpressionPair& other);
  ExpressionPair& operator=(const ExpressionPair& other);
  ExpressionPair(ExpressionPair&&) noexcept;
  ExpressionPair& operator=(ExpressionPair&&) noexcept;
  ~ExpressionPair();

  /// (f(t), g(t)).
  std::pair<double, double> operator()(double t) const;

 private:
  struct Impl;
  std::string first_, second_;
  std::unique_ptr<Impl> impl_;
};

/// Evaluates a constant expression such as "-pi/6" or "2*sqrt(2)" (no variables).
/// Throws InputError at `where` if it does not parse or is not finite.
double evaluate_constant(const std::string& text, const SourceLocation& where);

}  // namespace cotrack
