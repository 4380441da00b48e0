#include "cotrack/analysis/lyapunov.hpp"

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <algorithm>
#include <cmath>
#include <string>
#include <limits>
#include <stdexcept>

namespace cotrack::analysis {
namespace {

void check_sizes(const Eigen::VectorXd& v, const Eigen::MatrixXd& D, const char* who) {
  if (D.rows() != D.cols() || D.rows() != v.size())
    throw std::invalid_argument(std::string(who) + ": dimensions of the state and D differ");
}

double gk(const std::function<double(double)>& f, double a, double b, const PhiOptions& o) {
  if (!(b > a)) return 0.0;
  double error = 0.0;
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, a, b, o.max_depth,
                                                                       o.tolerance, &error);
}

}  // namespace

double V0(const Eigen::VectorXd& theta_bar, const Eigen::MatrixXd& D) {
  check_sizes(theta_bar, D, "V0");
  return 0.5 * theta_bar.dot(D * theta_bar);
}

double V1(const Eigen::VectorXd& x_bar, const Eigen::VectorXd& y_bar, const Eigen::MatrixXd& D) {
  check_sizes(x_bar, D, "V1");
  check_sizes(y_bar, D, "V1");
  return 0.5 * (x_bar.dot(D * x_bar) + y_bar.dot(D * y_bar));
}

double phi(double t, double T, const TimeFunction& omega0, const PhiOptions& options) {
  if (!(std::isfinite(T) && T > 0.0)) throw std::invalid_argument("phi: T must be positive");
  if (!std::isfinite(t)) throw std::invalid_argument("phi: t must be finite");
  const double a = t - T;
  // φ = 1 + (2/T) ∫_{t−T}^{t} (τ − t + T) ω0²(τ) dτ.
  const auto weighted = [&](double tau) {
    const double w = omega0(tau);
    return (tau - a) * w * w;
  };
  double integral = 0.0;
  if (a < 0.0 && options.pre_history == PhiOptions::PreHistory::hold_initial) {
    // Split at 0: ω0 is held (constant) on [a, min(t,0)], a kink at 0 otherwise.
    const double w0 = omega0(0.0);
    const double b = std::min(t, 0.0);
    // ∫_a^b (τ − a) w0² dτ = w0² (b − a)²/2, exactly.
    integral += w0 * w0 * (b - a) * (b - a) / 2.0;
    if (t > 0.0) integral += gk(weighted, 0.0, t, options);
  } else if (a < 0.0 && options.pre_history == PhiOptions::PreHistory::repeat_first_window) {
    if (t < 0.0) throw std::invalid_argument("phi: repeat_first_window needs t >= 0");
    // On [a, 0), ω0(τ) = ω0(τ + T): with u = τ + T ∈ [t, T], the weight τ − a is u − t.
    integral += gk([&](double u) {
      const double w = omega0(u);
      return (u - t) * w * w;
    }, t, T, options);
    if (t > 0.0) integral += gk(weighted, 0.0, t, options);
  } else {
    integral = gk(weighted, a, t, options);
  }
  const double value = 1.0 + 2.0 / T * integral;
  if (!std::isfinite(value))
    throw std::domain_error(
        "phi: the integral of omega0^2 over [t - T, t] is not finite (is omega0 defined "
        "before t = 0? see PhiOptions::pre_history)");
  return value;
}

double W1(double phi_t, double gamma, double omega0_t, const Eigen::VectorXd& x_bar,
          const Eigen::VectorXd& y_bar, const Eigen::MatrixXd& D) {
  check_sizes(x_bar, D, "W1");
  check_sizes(y_bar, D, "W1");
  return (phi_t + gamma) * V1(x_bar, y_bar, D) - omega0_t * x_bar.dot(D * y_bar);
}

double W2(double W1) { return std::log1p(W1); }

double W3(double W2) {
  if (std::isnan(W2)) return W2;
  if (std::abs(W2) < 0.5) {
    // W2 − 1 + e^{−W2} = Σ_{k≥2} (−W2)^k / k!  (alternating for W2 > 0, no cancellation
    // of the leading terms; 0.5^k/k! < 1e-17 after k = 16).
    double term = W2 * W2 / 2.0;
    double sum = 0.0;
    for (int k = 2; k < 40 && term != 0.0; ++k) {
      sum += term;
      term *= -W2 / (k + 1);
      if (std::abs(term) < 1e-18 * std::abs(sum)) break;
    }
    return sum;
  }
  return W2 + std::expm1(-W2);
}

double W3_of_W1(double W1) { return W3(W2(W1)); }

double Omega(double W3, double sigma, double V0) { return W3 + sigma * V0; }

LyapunovValues lyapunov_values(double t, const Eigen::VectorXd& x_bar,
                               const Eigen::VectorXd& y_bar, const Eigen::VectorXd& theta_bar,
                               const LyapunovParameters& p, const TimeFunction& omega0) {
  LyapunovValues v;
  v.V0 = V0(theta_bar, p.D);
  v.V1 = V1(x_bar, y_bar, p.D);
  v.phi = phi(t, p.T, omega0, p.phi);
  v.omega0 = omega0(t);
  v.W1 = W1(v.phi, p.gamma, v.omega0, x_bar, y_bar, p.D);
  v.W2 = W2(v.W1);
  v.W3 = W3(v.W2);
  v.Omega = Omega(v.W3, p.sigma, v.V0);
  return v;
}

}  // namespace cotrack::analysis
