#include "cotrack/leader/expression.hpp"

#include <muParser.h>

#include <cmath>
#include <numbers>
#include <utility>

namespace cotrack {

struct Expression::Impl {
  mu::Parser parser;
  mutable double t = 0.0;

  explicit Impl(const std::string& text) {
    parser.DefineConst("pi", std::numbers::pi);
    parser.DefineConst("e", std::numbers::e);
    parser.DefineVar("t", &t);
    parser.SetExpr(text);
  }
};

namespace {
/// The expression in a one-line message: at most 60 bytes, control bytes as '?'.
std::string shown(const std::string& text) {
  constexpr std::size_t kMax = 60;
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i)
    out += static_cast<unsigned char>(text[i]) < 0x20 ? '?' : text[i];
  // Do not end inside a UTF-8 sequence.
  while (!out.empty() && (static_cast<unsigned char>(out.back()) & 0xC0) == 0x80 && text.size() > kMax) out.pop_back();
  if (!out.empty() && static_cast<unsigned char>(out.back()) >= 0xC0 && text.size() > kMax) out.pop_back();
  return text.size() > kMax ? out + "..." : out;
}

std::string describe(const mu::Parser::exception_type& e, const std::string& text) {
  // muparser leaves the expression out of some errors ("Expression too long"), and quotes the
  // offending token, line breaks and all, in others (found by tests/fuzz): its message is
  // shown on one line too, cut at 200 bytes.
  std::string message;
  for (char c : e.GetMsg()) message += static_cast<unsigned char>(c) < 0x20 ? '?' : c;
  if (message.size() > 200) {
    message.resize(200);
    while (!message.empty() && (static_cast<unsigned char>(message.back()) & 0xC0) == 0x80) message.pop_back();
    if (!message.empty() && static_cast<unsigned char>(message.back()) >= 0xC0) message.pop_back();
    message += "...";
  }
  return "expression '" + shown(e.GetExpr().empty() ? text : e.GetExpr()) + "' does not parse: " + message +
         " (expected a formula in t using + - * / ^, sqrt, sin, cos, exp, pi, ...)";
}
}  // namespace

Expression::Expression(std::string text, SourceLocation where)
    : text_(std::move(text)), where_(std::move(where)) {
  try {
    impl_ = std::make_unique<Impl>(text_);
    impl_->parser.Eval();  // forces parsing now, so errors surface at load time
  } catch (const mu::Parser::exception_type& e) {
    throw InputError(where_, describe(e, text_));
  }
}

Expression Expression::of_time(const std::string& text, const SourceLocation& where) {
  Expression expr(text, where);
  const double v0 = expr(0.0);
  if (!std::isfinite(v0)) {
    throw InputError(where, "expression '" + shown(text) + "' is not finite at t = 0 (value " +
                                std::to_string(v0) + "); expected a finite function of t");
  }
  return expr;
}

Expression::Expression(const Expression& other) : Expression(other.text_, other.where_) {}
Expression& Expression::operator=(const Expression& other) {
  if (this != &other) *this = Expression(other);
  return *this;
}
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;
Expression::~Expression() = default;

double Expression::operator()(double t) const {
  impl_->t = t;
  return impl_->parser.Eval();
}

double Expression::derivative(double t) const {
  impl_->t = t;
  return impl_->parser.Diff(&impl_->t, t);
}

struct ExpressionPair::Impl {
  mu::Parser parser;
  mutable double t = 0.0;

  Impl(const std::string& first, const std::string& second) {
    parser.DefineConst("pi", std::numbers::pi);
    parser.DefineConst("e", std::numbers::e);
    parser.DefineVar("t", &t);
    parser.SetExpr("(" + first + "), (" + second + ")");
    int n = 0;
    parser.Eval(n);  // both parsed on their own already; this builds the joint bytecode
  }
};

ExpressionPair::ExpressionPair(const Expression& first, const Expression& second)
    : first_(first.text()), second_(second.text()), impl_(std::make_unique<Impl>(first_, second_)) {}
ExpressionPair::ExpressionPair(const ExpressionPair& other)
    : first_(other.first_), second_(other.second_), impl_(std::make_unique<Impl>(first_, second_)) {}
ExpressionPair& ExpressionPair::operator=(const ExpressionPair& other) {
  if (this != &other) *this = ExpressionPair(other);
  return *this;
}
ExpressionPair::ExpressionPair(ExpressionPair&&) noexcept = default;
ExpressionPair& ExpressionPair::operator=(ExpressionPair&&) noexcept = default;
ExpressionPair::~ExpressionPair() = default;

std::pair<double, double> ExpressionPair::operator()(double t) const {
  impl_->t = t;
  int n = 0;
  const double* v = impl_->parser.Eval(n);
  return {v[0], v[1]};
}

double evaluate_constant(const std::string& text, const SourceLocation& where) {
  double value = 0.0;
  try {
    mu::Parser parser;
    parser.DefineConst("pi", std::numbers::pi);
    parser.DefineConst("e", std::numbers::e);
    parser.SetExpr(text);
    value = parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw InputError(where, "'" + text + "' is not a number or a constant expression: " +
                                e.GetMsg() + " (expected e.g. 0.5, -pi/6, 2*sqrt(2))");
  }
  if (!std::isfinite(value)) {
    throw InputError(where, "'" + text + "' evaluates to " + std::to_string(value) +
                                "; expected a finite number");
  }
  return value;
}

}  // namespace cotrack
