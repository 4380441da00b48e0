#pragma once
// The paper's law against its rivals on one scenario (`cotrack compare`, docs/compare.md).
//
// Each law of the list runs the same scenario: the file with `controller.law` overridden
// (`sampled` (cont-000), `continuous` (cont-00), `naive-hold`, `kanayama` (K2)/(K4) of
// control/laws.hpp — sampled at T0 when the scenario gives a period), on the general simulator
// (sim/closed_loop.hpp), so a row is what `cotrack run --set controller.law=L` reports.
//
// With `runs` R > 1 or `initial_radius`, run r (0-based) draws its initial states exactly as
// `cotrack sweep` does for its run r: seed_r = derive_seed(seed, r), positions uniform in a disc
// of radius R around the scenario's, headings uniform in (−π, π] (random_pose_around, robots in
// id order), and the scenario's `seed` (the draws of delay, loss, noise) is derive_seed(seed_r, 2).
// Every law of run r starts from the same states. Without either, the scenario runs as it is.
//
// Measured per run, on the output grid t_j (analysis/run_metrics.hpp):
//   final error  E(t_final), E(t) = max_i ‖e_i(t)‖ the max formation error;
//   settling     the first t_j after which E < kSettleThreshold;
//   peak         max_j E(t_j);
//   mod 2π       E and the settling time again with each heading error wrapped into [−π, π]:
//                E_2π(t) = max_i ‖(e_x, e_y, remainder(e_θ, 2π))_i‖. The paper's law tracks θ_0 on
//                R (E's aim), Kanayama's (K2) only modulo 2π (it sees e_θ through sin and cos), so
//                a robot that ends one turn ahead is in formation in the plane and still 2π off in
//                E; E_2π shows the plane;
//   effort       (1/N) Σ_i ∫ (v_i² + ω_i²) dt of the applied commands, and the excess effort
//                (1/N) Σ_i ∫ ((v_i − v_0)² + (ω_i − ω_0)²) dt (what the feedback adds to the
//                leader's own motion), both as left Riemann sums over the output grid with the
//                command applied from t_j on (exact for a command constant between outputs);   (C1)
//   messages     per robot per second: every message put on the network (one per receiver,
//                the leader's included) over N · t_final; the paper's laws send one per edge of
//                the graph at every t_k, Kanayama's law one per robot from the leader (the
//                leader-to-all star); a continuous law communicates continuously (+inf).      (C2)
//
// A diverged run keeps its metrics up to the divergence and is flagged.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// The law names `--laws` accepts, in the order they are documented.
const std::vector<std::string>& compare_law_names();

/// Parses "sampled,continuous,kanayama,naive-hold" (any non-empty subset, no repeats).
/// Throws InputError with key "--laws" naming the first bad entry.
std::vector<std::string> parse_compare_laws(const std::string& text);

struct CompareSpec {
  /// Loads the scenario with extra "key=value" overrides (the law's).
  std::function<Scenario(const std::vector<std::string>& overrides)> load;
  std::vector<std::string> laws;
  std::size_t runs = 1;
  std::uint64_t seed = 0;
  std::optional<double> initial_radius;
};

struct CompareRun {
  std::string law;
  std::size_t run = 0;
  std::uint64_t seed = 0;          ///< seed_r (0 when the scenario runs as it is)
  double final_error = 0.0;
  std::optional<double> settling_time_s;
  double peak_error = 0.0;
  double final_error_mod2pi = 0.0;                 ///< E_2π(t_final)
  std::optional<double> settling_time_mod2pi_s;    ///< of E_2π
  double peak_error_mod2pi = 0.0;                  ///< max_j E_2π(t_j) (the table's; not in compare.csv)
  double effort = 0.0;             ///< (C1), per robot
  double excess_effort = 0.0;      ///< (C1), per robot
  double messages_per_robot_s = 0.0;         ///< (C2), +inf for a continuous law
  double leader_messages_per_robot_s = 0.0;  ///< the leader's share of (C2)
  bool diverged = false;
  std::vector<double> t;           ///< output times
  std::vector<double> error;       ///< E(t_j)
  std::vector<double> error_mod2pi;  ///< E_2π(t_j)
};

/// The lines `cotrack compare` prints under its table, which compares every law by E_2π (each
/// heading error mod 2π, the same way for every law): for each law whose median E(t_final) on
/// R (the paper's E, compare.csv's final_error) differs from its median E_2π(t_final) by more
/// than the convergence threshold, what the unwrapped error is and how many whole turns it
/// holds; and, when both `sampled` and `naive-hold` ran on a leader whose v0 and ω0 are
/// constant (neither expression uses t), that holding them at t_k changes nothing, so the two
/// laws coincide. `by_law` is in the order of `laws`.
std::vector<std::string> compare_notes(const Scenario& scenario, const std::vector<std::string>& laws,
                                       const std::vector<std::vector<CompareRun>>& by_law);

/// Whether neither leader.v nor leader.omega depends on t.
bool leader_is_constant(const Scenario& scenario);

/// Whether the spec draws initial states (runs > 1 or an initial radius).
inline bool compare_draws(const CompareSpec& spec) { return spec.runs > 1 || spec.initial_radius.has_value(); }

/// The scenario of law `law` for run `run` (initial states, seed), as compare_one() runs it.
Scenario compare_scenario(const CompareSpec& spec, const std::string& law, std::size_t run);

/// Runs law `law` (one of spec.laws) on run `run`; `progress` gets the fraction of its time done.
CompareRun compare_one(const CompareSpec& spec, const std::string& law, std::size_t run,
                       const std::function<void(double)>& progress = {});

}  // namespace cotrack
