#pragma once
// The paper's hypotheses checked by `cotrack monitor` on what it heard (the rules beyond stale,
// sampling against T0 and error, which runtime/fleet_monitor.hpp keeps): a pure function of the
// monitor's samples, broadcasts and commands, no DDS. FleetMonitor owns one and feeds it.
//
// Computed with the library's own functions (nothing re-derived):
//   - the Lyapunov functions V0, V1, W1, W3, Ω along the run and the checks of Theorems 1–3,
//     by analysis::LyapunovMonitor on the same Sample `cotrack run --lyapunov` gives it;
//   - the θ-limit (analysis::analyze_scenario, as `cotrack analyze`) and, with --analysis,
//     analyze's empirical limit (its JSON's sampling.empirical_limit);
//   - μ and the window T of Assumption 2 (analyze_scenario's assumptions.pe);
//   - the requested wheel speed of a command (model/drive.hpp's requested_wheel_speed);
//   - close approaches (BodyMetrics of analysis/bodies.hpp: distance below 2ρ);
//   - the twin: the library's run of the same scenario (sim/run.hpp, outputs at k·T0).
//
// Rules (each fires once when broken, again only after it held again; every violation counted):
//   sampling   (with the T0 check of fleet_monitor) an interval between consecutive samples of
//              sender j longer than the sampling limit: the empirical one when given, else the
//              θ-limit. value = the interval, limit = the limit.
//   age        a broadcast of sender j older on arrival than the delay breaking point of a
//              robustness CSV (--robustness with a network.delay column); without one, ages are
//              reported, not checked. The age is the monitor's own receipt of j's broadcast
//              (a message carries no word of what its receivers used: runtime/wire.hpp), so
//              every edge out of j shares it: on the system clock its take time − its stamp
//              (an upper bound: the monitor's wake-up adds to it); under sim time the fleet's
//              clock at the monitor's previous look − its stamp (a lower bound: it was not there
//              then; the monitor's lag behind an unpaced fleet does not enter). value = the age.
//   loss       the fraction of sender j's sample indices the monitor never heard over the last
//              kLossWindow indices, above the loss breaking point of a robustness CSV
//              (--robustness with a network.loss column). Without one: not checked.
//   lyapunov   a claim of the paper that applies to the run (analysis::LyapunovMonitor's checks:
//              the sampled law with T0 < T1*: V0(t_{k+m}) ≤ ϱ^{2m} V0(t_k), (sp-rho); the
//              continuous law: Ω non-increasing, (der-omega), and Theorem 2's K-exponential
//              bound) broke at this sample, as the library's check counts it (its tolerance).
//              value and limit = the two sides of the broken comparison (V0 and ϱ^{2m}V0 + tol;
//              Ω and Ω_prev + tol; ‖[x̄, ȳ, θ̄]‖ and M0 e^{−C3 t}), detail = the claim. No claim
//              applies (the paper's T0 = 0.04 > T1* = 0.0297, a period beyond the θ-limit, the
//              naive hold): reported not applicable, never fired.
//   pe         ∫ω0² over the last ⌈T/T0⌉ sample intervals (trapezoid on the leader's odometry
//              ω0 at t_k; the window is at least T, so a leader meeting Assumption 2 keeps it
//              ≥ μ up to the trapezoid's error) below μ. From t ≥ ⌈T/T0⌉·T0 on.
//   saturation a robot's commanded (v, ω) (its cmd_vel) needs a wheel faster than its drive's
//              limit. value = requested rad/s, limit = max_wheel_speed.
//   approach   two robots closer than 2ρ (safety radius ρ): one event per close approach,
//              robot = i, value = their distance at the sample, limit = 2ρ.
//   twin       |E_observed(t_k) − E_twin(t_k)| above the twin limit: --twin-limit, else a tenth
//              of max_t |E_twin,one-sample-old(t) − E_twin(t)| (the twin run again with
//              network.delay = T0: what data one sample old costs — the launch tests' bound).
//              The twin runs the scenario with its own network section, and with the nodes'
//              receive-side loss when given (TheoryOptions::fleet_loss, `cotrack launch --loss P
//              --seed S`: the simulator's channel on the same key, so it loses the very messages
//              the nodes drop). Loss the monitor measures on the wire is the loss rule's; the
//              twin does not model it (the report says how much it saw).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <future>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/analysis/bodies.hpp"
#include "cotrack/analysis/lyapunov_monitor.hpp"
#include "cotrack/analysis/scenario_analysis.hpp"
#include "cotrack/sim/run_contract.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack::runtime {

struct MonitorEvent;

/// Sample indices over which the `loss` rule's rate is measured.
inline constexpr std::int64_t kLossWindow = 100;

struct TheoryOptions {
  std::optional<double> empirical_limit_s;    ///< analyze's sampling.empirical_limit (--analysis)
  std::optional<double> loss_breaking_point;  ///< from a robustness CSV (--robustness)
  std::optional<double> delay_breaking_point_s;  ///< likewise: the limit of rule age
  std::optional<double> twin_limit;           ///< --twin-limit; none: derived (above)
  bool twin = true;                           ///< run the twin at all
  /// The fleet's nodes drop this fraction of what they receive, seeded (`cotrack launch --loss
  /// P --seed S`): the twin runs with network.loss = P and seed = S, as the launch's reference.
  struct FleetLoss {
    double probability = 0.0;
    std::uint64_t seed = 0;
  };
  std::optional<FleetLoss> fleet_loss;
};

/// The scenario the twin runs: `s`, with the fleet's receive-side loss when given.
Scenario twin_scenario(const Scenario& s, const TheoryOptions& options);

/// analyze's JSON (`cotrack analyze --json`): its sampling.empirical_limit. Bad input names the
/// file and key (InputError).
double empirical_limit_of_analysis(const std::string& path);

/// A robustness sweep's CSV (`cotrack sweep`, docs/robustness.md): the first grid value of its
/// network.loss or network.delay column whose median final_error exceeds 0.1 m (the studies'
/// breaking point), into `options`; no grid value breaks: nothing. Bad input: InputError.
void read_breaking_point(const std::string& path, TheoryOptions& options);

/// One sender's sampling and loss as the theory rules saw them.
struct SenderTheory {
  int robot = 0;
  double max_interval_s = 0.0;
  std::uint64_t heard = 0, missing = 0;  ///< sample indices heard / skipped (first to last heard)
  double max_window_loss = 0.0;          ///< largest loss fraction over a full window
  std::vector<double> ages_s;            ///< each broadcast's age on arrival (rule age), as heard
};

class MonitorTheory {
 public:
  MonitorTheory(const Scenario& scenario, const std::vector<int>& senders, const TheoryOptions& options);
  ~MonitorTheory();

  /// Sender index i's broadcast of sample k (newer than its last); `interval_s` when k − 1 was
  /// its last; `age_s` its age on arrival (rule age; NaN: not known).
  void on_broadcast(std::size_t i, std::int64_t k, double stamp_s, std::optional<double> interval_s, double age_s,
                    std::vector<MonitorEvent>& out);
  /// Robot r's command (v, ω) at t (its cmd_vel, taken at t on the fleet's clock).
  void on_command(int robot, double t_s, const Velocity& command, std::vector<MonitorEvent>& out);
  /// One sample of the formation (what `cotrack run` observes), its E.
  void on_sample(std::int64_t k, const Sample& sample, double max_error, std::vector<MonitorEvent>& out);

  std::uint64_t violations(const std::string& rule) const;
  /// The Lyapunov rows, one per sample (empty when the constants do not exist).
  const std::vector<analysis::LyapunovRow>& lyapunov() const noexcept { return lyapunov_rows_; }
  /// Whether rule lyapunov can fire: a claim of the paper applies to this run (else why not).
  bool lyapunov_applies() const noexcept { return lyapunov_why_not_.empty(); }
  const std::string& lyapunov_why_not() const noexcept { return lyapunov_why_not_; }
  std::optional<double> sampling_limit_s() const noexcept;
  /// The twin's limit (waits for the twin); none when it is not available.
  std::optional<double> twin_limit() const;
  /// The report's `theory` object (docs/runtime.md).
  nlohmann::ordered_json summary_json() const;

 private:
  struct Twin {
    std::vector<double> E;  ///< E(k·T0) of the twin, k = 0.. (NaN: none at k)
    double limit = 0.0;
    std::string limit_source;
    std::string why_not;    ///< not available: why
  };
  const Twin& twin() const;  ///< waits for the background run
  void fire(std::vector<MonitorEvent>& out, double t, int robot, const char* rule, double value, double limit,
            std::string detail = {});
  nlohmann::ordered_json lyapunov_rule_json() const;
  void check_lyapunov(const analysis::LyapunovChecks& before, const analysis::LyapunovRow& row,
                      std::vector<MonitorEvent>& out);

  const Scenario& scenario_;
  TheoryOptions options_;
  double T0_;
  analysis::ScenarioAnalysis analysis_;
  std::optional<analysis::LyapunovMonitor> lyapunov_monitor_;
  std::string lyapunov_reason_;
  std::vector<analysis::LyapunovRow> lyapunov_rows_;
  std::string lyapunov_why_not_;  ///< rule lyapunov: empty when a claim applies
  bool lyapunov_bad_ = false;
  // age
  std::vector<bool> age_bad_;
  // sampling, loss
  std::vector<SenderTheory> senders_;
  std::vector<std::deque<std::int64_t>> heard_k_;  ///< per sender, indices heard in the window
  std::vector<bool> interval_bad_, loss_bad_;
  // pe
  std::optional<double> pe_T_, pe_mu_;
  std::int64_t pe_intervals_ = 0;
  std::deque<double> omega0_sq_;
  double pe_min_ = HUGE_VAL, pe_min_at_ = 0.0;
  bool pe_bad_ = false;
  // saturation
  std::vector<double> max_wheel_;  ///< per robot (index r − 1), largest requested rad/s
  std::vector<bool> saturated_;
  std::uint64_t commands_ = 0;
  // approach
  std::optional<BodyMetrics> bodies_;
  std::size_t approaches_seen_ = 0;
  // twin
  mutable std::future<Twin> twin_future_;
  mutable std::optional<Twin> twin_;
  double twin_max_diff_ = 0.0, twin_max_at_ = 0.0;
  std::size_t twin_compared_ = 0;
  bool twin_bad_ = false;
  std::uint64_t v_age_ = 0, v_lyapunov_ = 0;
  std::uint64_t v_sampling_ = 0, v_loss_ = 0, v_pe_ = 0, v_saturation_ = 0, v_approach_ = 0, v_twin_ = 0;
};

}  // namespace cotrack::runtime
