#include "cotrack/analysis/scenario_analysis.hpp"

#include <array>
#include <cmath>
#include <limits>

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
  p.phi.pre_history = PhiOptions::PreHistory::repeat_first_window;
  return p;
}

Assumption2 assumption2(const Scenario& s) {
  const double horizon = s.simulation.t_final_s;
  Assumption2 out;
  OmegaBarCheck& omega = out.omega_bar;
  PECheck& pe_check = out.pe;
  // ω̄, then μ = inf_{t ≥ 0} ∫_t^{t+T} ω0² as the paper states it (windows in [0, horizon]).
  // φ of Claim 1 also needs ω0 on [−T, 0): lyapunov_parameters() extends it by the first
  // window (PreHistory::repeat_first_window), which keeps this μ (docs/analysis.md).
  const Expression w = s.leader.omega0_expression();
  omega = omega_bar([w](double t) { return w(t); }, [w](double t) { return w.derivative(t); }, horizon);
  const bool turns = std::isfinite(omega.value) && omega.value > 0.0;
  if (s.analysis.pe_window_s || turns) {
    const double T = s.analysis.pe_window_s ? *s.analysis.pe_window_s : default_pe_window(omega.value);
    pe_check = pe([w](double t) { return w(t); }, T, horizon);
  } else {
    // ω0 = 0 wherever it was measured: no window T gives ∫ ω0² > 0, and the default
    // T = 2π/ω̄ does not exist. μ = 0 for every T.
    pe_check.value = std::isfinite(omega.value) ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    pe_check.T = std::numeric_limits<double>::quiet_NaN();
    pe_check.pass = false;
    pe_check.note = std::isfinite(omega.value)
                        ? "Assumption 2 (PE) fails: omega0 = 0 on the whole horizon, so the integral of "
                          "omega0^2 over every window is 0 (mu = 0 for every T); without persistent "
                          "excitation the lateral errors need not converge"
                        : "Assumption 2 (PE) not measurable: omega0 is not finite on the horizon";
  }
  pe_check.horizon = horizon;
  return out;
}

namespace {
ScenarioAnalysis certificates(const Scenario& s, const AnalyzeOptions& options) {
  ScenarioAnalysis out;
  const double horizon = s.simulation.t_final_s;
  AssumptionsReport& A = out.assumptions;

  // Assumption 1: M measured on the leader's path.
  LeaderPathOptions lp;
  lp.step_s = options.leader_step_s;
  std::vector<std::array<double, 2>> positions;
  for (const Pose& p : leader_path(s.leader, horizon, lp)) positions.push_back({p.x, p.y});
  A.M = M(positions);

  // Assumption 2.
  const Assumption2 a2 = assumption2(s);
  A.omega_bar = a2.omega_bar;
  A.pe = a2.pe;
  A.pe_window_from_scenario = s.analysis.pe_window_s.has_value();
  const double T = A.pe.T;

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
    out.unavailable.push_back("graph, constants, sampling, theta-limit, empirical limit, kexp: Assumption 3 fails (no spanning tree "
        "from the leader)");
    return out;
  }
  out.graph = graph_certificate(in.H);
  out.theta_limit = theta_limit(in.H, in.komega);
  // T1* = h1/h2 needs only the graph and kω, not the leader (Theorem 3, Step 1).
  out.T1_star = (in.komega * out.graph->lambda_min_Q / out.graph->lambda_max_D) /
                (2.0 * in.komega * in.komega * out.graph->norm_H * out.graph->norm_DH / out.graph->lambda_min_D);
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

}  // namespace

ScenarioAnalysis analyze_scenario(const Scenario& s, const AnalyzeOptions& options) {
  ScenarioAnalysis out = certificates(s, options);
  if (options.empirical_limit) add_empirical_limit(s, out, options.empirical);
  return out;
}

void add_empirical_limit(const Scenario& s, ScenarioAnalysis& a, const EmpiricalLimitOptions& options) {
  if (!a.theta_limit) return;  // Assumption 3 fails: `unavailable` says why
  EmpiricalLimitOptions e = options;
  e.criterion = ConvergenceCriterion::of(s);  // analysis.threshold (analysis/convergence.hpp)
  if (e.upper_bound_s <= 0) e.upper_bound_s = *a.theta_limit * 1.001;  // θ̄ cannot converge there
  a.empirical = empirical_sampling_limit(s, e);
}

}  // namespace cotrack::analysis
