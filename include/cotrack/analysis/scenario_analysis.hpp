#pragma once
// `cotrack analyze`: the paper's assumptions measured for a scenario, and every
// certificate constant that follows from them — plain data, no printing.
//
// Measured over the scenario's horizon [0, t_final]:
//   Assumption 1  M  = max_t max(|x0(t)|, |y0(t)|)   on the leader's path (sim/leader_path)
//   Assumption 2  ω̄  = max(sup|ω0|, sup|ω̇0|);  μ = inf_t ∫_t^{t+T} ω0²  with T the
//                 scenario's analysis.pe_window or 2π/ω̄ (the report says which)
//   Assumption 3  a directed spanning tree rooted at the leader
//
// μ is judged as the paper's Assumption 2 states it: windows [t, t + T] with t >= 0 (here
// t ∈ [0, t_final − T]). φ(t) of (SLF-nominal) integrates ω0 over [t − T, t], before t = 0
// for t < T, where the paper is silent. cotrack extends ω0 there by its first window,
// ω0(τ) = ω0(τ + T) on [−T, 0) (PhiOptions::PreHistory::repeat_first_window): then
// ∫_{t−T}^{t} ω0² = ∫_0^T ω0² >= μ for t ∈ [0, T], so Claim 1's φ̇ <= 2ω̄² − 2μ/T holds at
// every t >= 0 with the very μ reported, and |ω0| <= ω̄ on the extension too.
// ω̄ = 0 (the leader never turns): μ = 0 for every T, T has no default (NaN), PE fails.
//
// A failed assumption is reported, not thrown: the certificates that need it are left
// empty and `unavailable` says why.

#include <optional>
#include <string>
#include <vector>

#include "cotrack/analysis/assumptions.hpp"
#include "cotrack/analysis/certificates.hpp"
#include "cotrack/analysis/lyapunov.hpp"
#include "cotrack/analysis/sampling_limit.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::analysis {

struct AnalyzeOptions {
  bool empirical_limit = true;      ///< bisect for the empirical sampling limit (simulations)
  EmpiricalLimitOptions empirical;  ///< its tolerance and budget (the criterion is the scenario's)
  double leader_step_s = 0.01;      ///< grid on which M is measured
};

struct AssumptionsReport {
  MCheck M;
  OmegaBarCheck omega_bar;
  PECheck pe;
  bool pe_window_from_scenario = false;  ///< else the default 2π/ω̄
  bool spanning_tree = false;
  std::vector<int> unreachable;  ///< robots the leader cannot reach
  bool all_pass() const { return M.pass && omega_bar.pass && pe.pass && spanning_tree; }
};

struct ScenarioAnalysis {
  AssumptionsReport assumptions;
  CertificateInputs inputs;                 ///< what the constants were computed from
  std::optional<GraphCertificate> graph;    ///< needs Assumption 3
  std::optional<Constants> constants;       ///< needs all assumptions
  std::optional<SamplingBounds> sampling;   ///< needs all assumptions
  std::optional<double> theta_limit;        ///< needs Assumption 3
  std::optional<double> T1_star;            ///< h1/h2 of Theorem 3: needs Assumption 3 only
  std::optional<EmpiricalLimit> empirical;  ///< needs Assumption 3 (simulation)
  /// Why `empirical` is empty when Assumption 3 holds (reported as sampling.empirical_reason).
  std::string empirical_absent = "not searched (--no-empirical)";
  std::optional<KExpBound> kexp;            ///< needs all assumptions
  double r0 = 0.0;                          ///< ‖[x̄(0), ȳ(0), θ̄(0)]‖ of the scenario
  std::vector<std::string> unavailable;     ///< "constants: Assumption 2 (PE) fails", …
};

/// Everything above; with options.empirical_limit also the empirical limit (add_empirical_limit).
ScenarioAnalysis analyze_scenario(const Scenario& scenario, const AnalyzeOptions& options = {});

/// The empirical sampling limit (analysis/sampling_limit.hpp) of an analysis made without it,
/// judged by the scenario's analysis.threshold and bounded above by 1.001 × its θ-limit:
/// nothing without a θ-limit (Assumption 3 fails; `unavailable` says so). The certificates
/// need no simulation, so `cotrack analyze` reports them before it starts this.
void add_empirical_limit(const Scenario& scenario, ScenarioAnalysis& analysis, const EmpiricalLimitOptions& options);

/// Assumption 2 alone, measured on [0, t_final] as analyze_scenario does (`cotrack run` uses
/// it to say when the leader is not persistently exciting).
struct Assumption2 {
  OmegaBarCheck omega_bar;
  PECheck pe;
};
Assumption2 assumption2(const Scenario& scenario);

/// ω0 extended before t = 0 by ω0(0) (the extension cotrack used before the first window's).
TimeFunction omega0_held_before_start(const Scenario& scenario);

/// Stacked error coordinates (x̄, ȳ, θ̄) of (error-sys) of offset-shifted poses (leader first).
struct ErrorVectors {
  Eigen::VectorXd xbar, ybar, thetabar;
  double norm() const;
};
ErrorVectors error_vectors(std::span<const Pose> shifted_poses);

/// The Lyapunov parameters (D, γ, σ, T, φ with ω0 extended by its first window) of an analysis.
LyapunovParameters lyapunov_parameters(const ScenarioAnalysis& a);

}  // namespace cotrack::analysis
