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

/// Evaluates a constant expression such as "-pi/6" or "2*sqrt(2)" (no variables).
/// Throws InputError at `where` if it does not parse or is not finite.
double evaluate_constant(const std::string& text, const SourceLocation& where);

}  // namespace cotrack
