#include "cotrack/use/requests.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "cotrack/analysis/certificates.hpp"
#include "cotrack/error.hpp"
#include "cotrack/io/network_report.hpp"
#include "cotrack/sim/output_schedule.hpp"

namespace cotrack {

double RequestLimits::max_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 8.0 * 1024 * 1024 * 1024;  // unknown: assume 16 GB
  return 0.5 * static_cast<double>(pages) * static_cast<double>(page);
}

std::string human_bytes(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000 && u < 6) bytes /= 1000, ++u;
  if (bytes >= 1000) return fmt::format("{:.3g} EB", bytes);
  return fmt::format("{:.3g} {}", bytes, units[u]);
}

std::string human_count(double n) {
  if (n < 1e7 && n == std::floor(n)) return fmt::format("{:.0f}", n);
  return fmt::format("{:.3g}", n);
}

void refuse_above(double amount, double limit, const std::string& what, const std::string& source,
                  const std::string& key, const std::string& change, bool force) {
  if (!(amount > limit) || force) return;
  throw InputError({source, 0, key}, what + ", above the limit of " + human_count(limit) +
                                         " (docs/reliability.md); " + change + ", or pass --force");
}

void refuse_bytes_above(double amount, double limit, const std::string& what, const std::string& source,
                        const std::string& key, const std::string& change, bool force) {
  if (!(amount > limit) || force) return;
  throw InputError({source, 0, key}, what + ", above the limit of " + human_bytes(limit) +
                                         " (docs/reliability.md); " + change + ", or pass --force");
}

double check_leader_turn(const Scenario& s, bool force) {
  const double t_final = s.simulation.t_final_s;
  double sup = 0.0;
  for (int j = 0; j <= 1000; ++j) sup = std::max(sup, std::abs(s.leader.omega0(t_final * j / 1000.0)));
  const double turn = sup * t_final;
  refuse_above(turn, RequestLimits::max_leader_turn_rad,
               fmt::format("the leader would turn about {} rad over [0, {}] s (|omega0| up to {:.3g} rad/s), "
                           "each radian costing integration steps",
                           human_count(turn), t_final, sup),
               s.source, "leader.omega", "lower leader.omega or simulation.t_final", force);
  return turn;
}

void refuse_imperfections(const Scenario& s, const std::string& command) {
  const Imperfections& m = s.imperfections;
  const char* key = m.network.has_delay()                              ? "network.delay"
                    : m.network.has_loss()                             ? "network.loss"
                    : m.network.compensation != Compensation::none     ? "network.compensation"
                    : m.noise.any()                                    ? "sensing.noise"
                    : !m.clocks.ideal()                                ? "clocks"
                    : !m.schedule.is_static()                          ? "graph.schedule"
                                                                       : nullptr;
  if (key)
    throw InputError({s.source, 0, key},
                     "cotrack " + command + " does not simulate this imperfection yet, and will not "
                     "silently run the ideal loop instead; remove the key (cotrack validate accepts it)");
}

void refuse_drive(const Scenario& s, const std::string& command, const std::string& why) {
  for (const RobotSpec& r : s.robots)
    if (r.drive)
      throw InputError({s.source, 0, "drive"},
                       "robot " + std::to_string(r.id) + " has a differential-drive base, and cotrack " + command +
                           " " + why + "; `cotrack run` saturates it, or remove drive");
}

void refuse_continuous_with_imperfections(const Scenario& s) {
  if ((s.controller.law != Law::continuous && s.controller.law != Law::kanayama) || s.imperfections.ideal()) return;
  const std::vector<std::string> keys = imperfection_keys(s.imperfections);
  throw InputError({s.source, 0, "controller.law"},
                   std::string(s.controller.law == Law::kanayama ? "Kanayama's law without a period"
                                                                 : "the continuous law") +
                       " has no sampling instants, so " + keys.front() +
                       " cannot act on it; use controller.law: sampled or naive-hold" +
                       (s.controller.law == Law::kanayama ? ", or give controller.period" : ""));
}

ScenarioLoader study_loader(ScenarioLoader load, std::vector<std::string> overrides) {
  return [load = std::move(load), overrides = std::move(overrides)](const std::vector<std::string>& extra) {
    std::vector<std::string> all = overrides;
    all.insert(all.end(), extra.begin(), extra.end());
    Scenario s = load(all);
    refuse_continuous_with_imperfections(s);
    return s;
  };
}

RunEstimate estimate_run(const Scenario& s) {
  RunEstimate e;
  const double n = s.num_robots();
  const double t_final = s.simulation.t_final_s;
  // The output times (sim/output_schedule.hpp) and one to spare.
  e.outputs = OutputSchedule::count(s.simulation.output_period_s, t_final) + 1;
  e.rows = e.outputs * (2 * n + 1);
  e.bytes = e.outputs * ((n + 1) * 105 + n * 140);
  if (s.controller.law == Law::continuous) {
    // Dormand–Prince is stable for h·|λ| below about 3.3; |λ(k H)| <= k · 2 max row sum of H
    // (Gershgorin), k the larger gain: the stiffest mode sets the step.
    double row = 0;
    const Eigen::MatrixXd H = s.graph.H();
    for (Eigen::Index i = 0; i < H.rows(); ++i) row = std::max(row, H.row(i).cwiseAbs().sum());
    const double k = std::max(s.controller.gains.kv, s.controller.gains.komega);
    e.work_key = s.controller.gains.komega >= s.controller.gains.kv ? "controller.komega" : "controller.kv";
    e.robot_samples = n * std::max(e.outputs, t_final * k * row / 3.3);
  } else {
    e.robot_samples = n * std::max(e.outputs, t_final / s.controller.period_s);
    if (e.outputs > t_final / s.controller.period_s) e.work_key = "simulation.output_period";
  }
  return e;
}

RunBackstops check_run_request(const Scenario& scenario, bool lyapunov, bool force, Engine requested) {
  refuse_continuous_with_imperfections(scenario);
  // The engine (sim/run.hpp): --engine fleet on a scenario it cannot run exactly is refused
  // here, naming the key, before anything is written.
  const EngineChoice engine = choose_engine(scenario, requested);
  // --lyapunov checks the paper's claims (Theorems 1-3), which are about its own periodic law.
  if (lyapunov && is_kanayama(scenario.controller.law))
    throw InputError({scenario.source, 0, "controller.law"},
                     "--lyapunov checks the paper's claims about its own laws; Kanayama's law has no such claims here");
  if (lyapunov && !scenario.controller.trigger.periodic())
    throw InputError({scenario.source, 0, "controller.trigger"},
                     "--lyapunov checks the paper's claims about periodic sampling; remove controller.trigger");
  RunBackstops b;
  b.engine = engine;
  // The cost, before anything is started or written.
  b.cost = estimate_run(scenario);
  const RunEstimate& cost = b.cost;
  refuse_bytes_above(cost.bytes, RequestLimits::max_output_bytes,
                     fmt::format("cotrack run would write {} rows (about {}) to trajectory.csv and errors.csv",
                                 human_count(cost.rows), human_bytes(cost.bytes)),
                     scenario.source, "simulation.output_period",
                     "raise simulation.output_period or lower simulation.t_final", force);
  refuse_above(cost.robot_samples, RequestLimits::max_run_robot_samples,
               fmt::format("cotrack run would simulate {} robot-samples ({} robots; at 1-2 µs each, about {:.2g} s)",
                           human_count(cost.robot_samples), scenario.num_robots(), cost.robot_samples * 1.5e-6),
               scenario.source, cost.work_key,
               std::string("change ") + cost.work_key + ", lower simulation.t_final, or use cotrack fleet", force);
  check_leader_turn(scenario, force);
  if (scenario.controller.law != Law::continuous && scenario.num_robots() <= 300) {
    // (Up to 300 robots: the θ-limit is a dense eigen-decomposition, O(N³), 0.1 s at 300.)
    // Beyond the θ-limit the heading errors grow geometrically (ρ(I − kω T0 H) > 1): said
    // before the run. It stops, as every run does, by the divergence rule (sim/divergence.hpp).
    double limit = HUGE_VAL;
    try {
      limit = analysis::theta_limit(scenario.graph.H(), scenario.controller.gains.komega);
    } catch (const std::domain_error&) {  // no spanning tree (the loader refuses that already)
    }
    if (scenario.controller.period_s >= limit)
      b.note = fmt::format(
          "controller.period T0 = {} s is beyond the heading limit {:.3g} s "
          "(rho(I - komega T0 H) >= 1 for komega = {}): the headings diverge; the run stops once the max "
          "formation error passes simulation.divergence_bound = {}. Lower controller.period or controller.komega "
          "to converge.",
          scenario.controller.period_s, limit, scenario.controller.gains.komega, scenario.simulation.divergence_bound);
  }
  if (!force)  // a backstop for what the estimate cannot see (docs/reliability.md)
    b.max_steps = static_cast<std::size_t>(1e6 + 1000 * cost.robot_samples / scenario.num_robots());
  return b;
}

void check_analyze_request(const Scenario& s, bool force) {
  if (is_kanayama(s.controller.law))
    throw InputError({s.source, 0, "controller.law"},
                     "cotrack analyze certifies the paper's laws (Theorems 1-3); Kanayama's law has no "
                     "certificate here; use `cotrack run` or `cotrack compare`");
  if (!s.controller.trigger.periodic())
    throw InputError({s.source, 0, "controller.trigger"},
                     "cotrack analyze certifies the paper's periodic sampled loop; event-triggered broadcasting "
                     "has no certificate here; use `cotrack run`");
  refuse_imperfections(s, "analyze");
  refuse_drive(s, "analyze", "judges the paper's loop, whose commands are unbounded");
  check_leader_turn(s, force);  // M is measured on the leader's integrated path
  const double n = s.num_robots();
  refuse_above(n, RequestLimits::max_dense_robots,
               fmt::format("cotrack analyze would decompose dense {0}x{0} matrices (eigenvalues, SVDs: O(N^3), "
                           "about {1:.2g} s)", s.num_robots(), 3.0 * std::pow(n / 1000.0, 3)),
               s.source, "robots", "analyze fewer robots", force);
}

SweepCost check_sweep_request(const SweepSpec& spec, const std::string& out, bool force) {
  SweepCost c;
  // Reports of `cotrack run` that the sweep's columns do not carry: said, not silently dropped.
  // (A drive changes the runs themselves, and the sweep simulates it.)
  if (const Scenario s = spec.load({}); s.bodies.any())
    c.note = fmt::format("{} reported by `cotrack run` only; the sweep's rows do not carry it",
                         s.bodies.safety_radius_m && s.bodies.arena ? "safety and arena are"
                         : s.bodies.safety_radius_m                  ? "safety is"
                                                                    : "arena is");
  // The size of the study before any grid point is built: runs x grid points, this shard's.
  double total = static_cast<double>(spec.runs);
  for (const SweepParam& p : spec.params) total *= p.count;
  c.runs = std::ceil(total / spec.shards);
  c.bytes = c.runs * (60.0 + 20.0 * static_cast<double>(spec.params.size()));
  refuse_above(c.runs, RequestLimits::max_sweep_runs,
               fmt::format("cotrack sweep would do {} runs{} in this process, each a whole simulation, and "
                           "write about {}", human_count(c.runs), spec.shards > 1 ? " (its shard)" : "",
                           human_bytes(c.bytes)),
               "--runs", "--runs", "lower --runs or a --param's N, or split it with --shard I/M", force);
  refuse_bytes_above(c.bytes, RequestLimits::max_output_bytes,
                     fmt::format("cotrack sweep would write about {}", human_bytes(c.bytes)), out, "--out",
                     "lower --runs", force);
  return c;
}

std::tuple<double, double, int> parse_period_sweep(const std::string& text) {
  const SourceLocation where{"--sweep-period", 0, "--sweep-period"};
  double a = 0, b = 0;
  int n = 0;
  char c1 = 0, c2 = 0;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%lf%c%lf%c%d%c", &a, &c1, &b, &c2, &n, &rest) != 5 || c1 != ':' || c2 != ':')
    throw InputError(where, "'" + text + "' is not A:B:N (expected e.g. 0.01:2:40)");
  if (!(a > 0) || !(b > a) || n < 2 || !std::isfinite(b))
    throw InputError(where, "'" + text + "': expected 0 < A < B and N ≥ 2");
  return {a, b, n};
}

void check_period_sweep(const std::string& text, bool force) {
  const int points = std::get<2>(parse_period_sweep(text));
  refuse_above(points, RequestLimits::max_period_sweep_points,
               fmt::format("cotrack analyze --sweep-period would run {} simulations of the whole horizon", points),
               "--sweep-period", "--sweep-period", "use fewer periods N in A:B:N", force);
}

}  // namespace cotrack
