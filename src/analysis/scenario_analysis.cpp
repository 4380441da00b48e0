#include "cotrack/analysis/scenario_analysis.hpp"

#include <array>
#include <cmath>

#include "cotrack/model/error_coordinates.hpp"
#include "cotrack/sim/leader_path.hpp"

namespace cotrack::analysis {

TimeFunction omega0_held_before_start(const Scenario& s) {
  const double w_start = s.leader.omega0(0.0);
  // Expression is not thread-safe; each TimeFunction owns its copy.
  return [w = s.leader.omega0_expression(), w_start](double t) { return t < 0 ? w_start : w(t); };
}

double ErrorVectors::norm() const {
  return std::sqrt(xbar.squaredNorm() + ybar.squaredNorm() + thetabar.squaredNorm());
}

ErrorVectors error_vectors(std::span<const Pose> shifted) {
  const auto n = static_cast<Eigen::Index>(shifted.size() - 1);
  ErrorVectors e{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const ErrorCoordinates c = error_coordinates(shifted[static_cast<std::size_t>(i) + 1], shifted[0]);
    e.xbar(i) = c.xbar, e.ybar(i) = c.ybar, e.thetabar(i) = c.thetabar;
  }
  return e;
}

LyapunovParameters lyapunov_parameters(const ScenarioAnalysis& a) {
  LyapunovParameters p;
  p.D = a.graph->D;
  p.gamma = a.constants->gamma;
  p.sigma = a.constants->sigma;
  p.T = a.inputs.T;
  p.phi.pre_history = PhiOptions::PreHistory::hold_initial;
  return p;
}

ScenarioAnalysis analyze_scenario(const Scenario& s, const AnalyzeOptions& options) {
  ScenarioAnalysis out;
  const double horizon = s.simulation.t_final_s;
  AssumptionsReport& A = out.assumptions;

  // Assumption 1: M measured on the leader's path.
  LeaderPathOptions lp;
  lp.step_s = options.leader_step_s;
  std::vector<std::array<double, 2>> positions;
  for (const Pose& p : leader_path(s.leader, horizon, lp)) positions.push_back({p.x, p.y});
  A.M = M(positions);

  // Assumption 2: ω̄, then μ for the window T over the held extension of ω0.
  const Expression w = s.leader.omega0_expression();
  A.omega_bar = omega_bar([w](double t) { return w(t); }, [w](double t) { return w.derivative(t); },
                          horizon);
  A.pe_window_from_scenario = s.analysis.pe_window_s.has_value();
  const double T = A.pe_window_from_scenario ? *s.analysis.pe_window_s
                                             : default_pe_window(A.omega_bar.value);
  const TimeFunction held = omega0_held_before_start(s);
  // Windows [t, t + T] for t ∈ [−T, horizon − T]: shift time by T.
  A.pe = pe([held, T](double u) { return held(u - T); }, T, horizon + T);
  A.pe.T = T;
  A.pe.horizon = horizon;

  // Assumption 3.
  A.unreachable = s.graph.unreachable_from_leader();
  A.spanning_tree = A.unreachable.empty();

  // r0 of Theorem 2 from the scenario's initial state.
  std::vector<Pose> shifted;
  shifted.push_back(s.leader.initial_pose());
  for (const RobotSpec& r : s.robots) shifted.push_back(shift_by_offset(r.initial_pose, r.offset));
  out.r0 = error_vectors(shifted).norm();

  CertificateInputs& in = out.inputs;
  in.H = s.graph.H();
  in.kv = s.controller.gains.kv;
  in.komega = s.controller.gains.komega;
  in.M = A.M.value;
  in.omega_bar = A.omega_bar.value;
  in.T = T;
  in.mu = A.pe.value;
  in.T0 = s.controller.period_s;

  if (!A.spanning_tree) {
    out.unavailable.push_back("graph, constants, sampling, kexp: Assumption 3 fails (no spanning tree from the leader)");
    return out;
  }
  out.graph = graph_certificate(in.H);
  out.theta_limit = theta_limit(in.H, in.komega);
  if (options.empirical_limit) {
    EmpiricalLimitOptions e = options.empirical;
    if (e.upper_bound_s <= 0) e.upper_bound_s = *out.theta_limit * 1.001;  // θ̄ cannot converge there
    out.empirical = empirical_sampling_limit(s, e);
  }
  std::vector<std::string> failed;
  if (!A.M.pass) failed.push_back("Assumption 1 (bounded leader)");
  if (!A.omega_bar.pass) failed.push_back("Assumption 2 (bounded ω0, ω̇0)");
  if (!A.pe.pass) failed.push_back("Assumption 2 (persistent excitation)");
  if (!failed.empty()) {
    std::string why;
    for (const std::string& f : failed) why += (why.empty() ? "" : ", ") + f;
    out.unavailable.push_back("constants, sampling bounds, kexp: " + why + " fails");
    return out;
  }
  out.constants = certificate_constants(in, *out.graph);
  out.sampling = sampling_bounds(in, *out.graph, *out.constants);
  out.kexp = kexp_bound(out.r0, in, *out.graph, *out.constants);
  return out;
}

}  // namespace cotrack::analysis
