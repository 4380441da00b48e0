#include "cotrack/io/analysis_json.hpp"

#include <fmt/format.h>

#include <cmath>

namespace cotrack {
namespace {

using json = nlohmann::ordered_json;

/// Non-finite numbers are not JSON: write them as null (and keep the reason elsewhere).
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json matrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(num(m(i, j)));
    rows.push_back(row);
  }
  return rows;
}

json claim(const analysis::ClaimCheck& c) {
  json j = {{"applies", c.applies},          {"comparisons", c.comparisons},
            {"not_compared", c.not_compared}, {"violations", c.violations},
            {"worst_margin", num(c.worst_margin)}, {"worst_at", num(c.worst_at_s)}};
  if (!c.applies) j["why_not"] = c.why_not;
  return j;
}

}  // namespace

json lyapunov_checks_json(const analysis::LyapunovChecks& c) {
  return {{"omega_nonincreasing", claim(c.omega_nonincreasing)},
          {"v0_contraction", claim(c.v0_contraction)},
          {"kexp_bound", claim(c.kexp_bound)},
          {"rho", num(c.rho)},
          {"tolerance", "relative 1e-9 plus absolute 1e-12 between output times"},
          {"comparisons", c.comparisons()},
          {"violations", c.violations()}};
}

json analysis_json(const Scenario& s, const analysis::ScenarioAnalysis& a) {
  const auto& A = a.assumptions;
  json unreachable = json::array();
  for (int i : A.unreachable) unreachable.push_back(i);
  json out = {
      {"name", s.name},
      {"law", law_name(s.controller.law)},
      {"kv", s.controller.gains.kv},
      {"komega", s.controller.gains.komega},
      {"period", s.controller.period_s},
      {"horizon", s.simulation.t_final_s},
      {"assumptions",
       {{"M", {{"value", num(A.M.value)}, {"pass", A.M.pass}, {"measured", true}, {"note", A.M.note}}},
        {"omega_bar", {{"value", num(A.omega_bar.value)}, {"pass", A.omega_bar.pass},
                       {"sup_omega0", num(A.omega_bar.sup_omega0)},
                       {"sup_omega0_dot", num(A.omega_bar.sup_omega0_dot)}, {"note", A.omega_bar.note}}},
        {"T", {{"value", num(A.pe.T)}, {"source", A.pe_window_from_scenario ? "analysis.pe_window" : "default 2*pi/omega_bar"}}},
        {"mu", {{"value", num(A.pe.value)}, {"pass", A.pe.pass}, {"t_inf", num(A.pe.t_inf)}, {"note", A.pe.note}}},
        {"spanning_tree", {{"value", A.spanning_tree}, {"pass", A.spanning_tree}, {"unreachable", unreachable}}}}},
      {"r0", num(a.r0)},
  };
  json unavailable = json::array();
  for (const std::string& u : a.unavailable) unavailable.push_back(u);
  out["unavailable"] = unavailable;
  if (a.graph) {
    const auto& g = *a.graph;
    json eig = json::array();
    for (Eigen::Index k = 0; k < g.eigenvalues_H.size(); ++k)
      eig.push_back({num(g.eigenvalues_H[k].real()), num(g.eigenvalues_H[k].imag())});
    out["graph"] = {{"H", matrix(g.H)}, {"eigenvalues_H", eig}, {"D", matrix(g.D)}, {"Q", matrix(g.Q)},
                    {"D_construction", "D = diag(xi_i/eta_i), eta = H^-1 1, xi = H^-T 1 (M-matrix theorem)"},
                    {"lambda_min_Q", num(g.lambda_min_Q)}, {"lambda_min_D", num(g.lambda_min_D)},
                    {"lambda_max_D", num(g.lambda_max_D)}, {"norm_H", num(g.norm_H)},
                    {"norm_DH", num(g.norm_DH)}};
  }
  if (a.constants) {
    const auto& c = *a.constants;
    out["constants"] = {{"epsilon", num(c.epsilon)}, {"gamma", num(c.gamma)}, {"C0", num(c.C0)},
                        {"C0bar", num(c.C0bar)}, {"C1", num(c.C1)}, {"C2", num(c.C2)},
                        {"C3", num(c.C3)}, {"C4", num(c.C4)}, {"C5", num(c.C5)}, {"L1", num(c.L1)},
                        {"L2", num(c.L2)}, {"L3", num(c.L3)}, {"sigma", num(c.sigma)},
                        {"h1", num(c.h1)}, {"h2", num(c.h2)}, {"W_at_C0", num(c.W_at_C0)},
                        {"phi_bound_holds", c.phi_bound_holds}};
  }
  json sampling = json::object();
  if (a.sampling) {
    const auto& b = *a.sampling;
    sampling = {{"T1_star", num(b.T1_star)}, {"T2_star", num(b.T2_star)},
                {"T2_star_a", num(b.T2_star_a)}, {"T2_star_b", num(b.T2_star_b)},
                {"T_star", num(b.T_star)}, {"rho", num(b.rho)}, {"chi", num(b.chi)},
                {"T0_admissible", b.T0_admissible}};
  }
  if (!a.sampling && a.T1_star) sampling["T1_star"] = num(*a.T1_star);  // needs only the graph and kω
  if (a.theta_limit) sampling["theta_limit"] = num(*a.theta_limit);
  if (a.empirical && !a.empirical->found) {
    // No limit: said, with why and what it cost (the certificates above stand).
    sampling["empirical_found"] = false;
    sampling["empirical_reason"] = a.empirical->reason;
    sampling["empirical_criterion"] = fmt::format("E(t_final) < {:g} (analysis.threshold)",
                                                  a.empirical->options.criterion.converged_error);
    if (!a.empirical->stopped.empty()) sampling["empirical_stopped"] = a.empirical->stopped;
    sampling["empirical_trials"] = a.empirical->trials.size();
    sampling["empirical_cpu_s"] = a.empirical->cpu_s;
  } else if (!a.empirical && a.theta_limit) {
    sampling["empirical_found"] = false;
    sampling["empirical_reason"] = a.empirical_absent;
  }
  if (a.empirical && a.empirical->found) {
    sampling["empirical_limit"] = num(a.empirical->limit_s);
    sampling["empirical_failing"] = num(a.empirical->failing_s);
    sampling["empirical_criterion"] = fmt::format(
        "sampled loop from the scenario's initial state over [0, t_final] stays finite and ends "
        "with max formation error below {:g}; bisection to {:g}%",
        a.empirical->options.criterion.converged_error, 100 * a.empirical->options.relative_tolerance);
    sampling["empirical_trials"] = a.empirical->trials.size();
    if (!a.empirical->stopped.empty()) sampling["empirical_stopped"] = a.empirical->stopped;
  }
  if (a.sampling && a.empirical && a.empirical->found) sampling["empirical_limit_over_T_star"] = num(a.empirical->limit_s / a.sampling->T_star);
  if (a.sampling && a.theta_limit) sampling["theta_limit_over_T_star"] = num(*a.theta_limit / a.sampling->T_star);
  if (!sampling.empty()) out["sampling"] = sampling;
  if (a.kexp) {
    const auto& k = *a.kexp;
    out["kexp"] = {{"r0", num(k.r0)}, {"M0", num(k.M0)}, {"C3", num(k.C3)},
                   {"delta1", num(k.delta1)}, {"delta2", num(k.delta2)}, {"delta", num(k.delta)},
                   {"delta_bar", num(k.delta_bar)}, {"Delta0", num(k.Delta0)}};
  }
  return out;
}

}  // namespace cotrack
