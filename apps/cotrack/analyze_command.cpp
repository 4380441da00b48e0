// `cotrack analyze`: the paper's assumptions and certificates for a scenario, and the
// real sampling limit found by simulation.

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "budget.hpp"
#include "commands.hpp"
#include "cotrack/analysis/sampling_limit.hpp"
#include "cotrack/analysis/scenario_analysis.hpp"
#include "cotrack/error.hpp"
#include "cotrack/io/analysis_json.hpp"
#include "cotrack/csv.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "cotrack/study/period_sweep.hpp"
#include "plotting.hpp"
#include "terminal.hpp"

namespace cotrack::cli {
namespace {

struct AnalyzeArgs {
  ScenarioArgs scenario;
  std::string json_path;
  std::string sweep;  ///< A:B:N
  std::string out;
  bool no_empirical = false;
  bool force = false;
  bool plot = false;
  double empirical_budget_s = 5.0;
};

const char* mark(bool pass) { return pass ? "pass" : "FAIL"; }

/// Why a section of the report is empty: the failed assumptions `unavailable` names for it.
std::string why_empty(const analysis::ScenarioAnalysis& a, const std::string& section) {
  for (const std::string& u : a.unavailable)
    if (u.find(section) != std::string::npos) return u.substr(u.find(':') + 2);
  return "not computed";
}

void print_report(const Scenario& s, const analysis::ScenarioAnalysis& a) {
  const auto& A = a.assumptions;
  fmt::print("{} — {} law, kv = {}, kω = {}, T0 = {} s, horizon {} s\n", s.name,
             law_name(s.controller.law), s.controller.gains.kv, s.controller.gains.komega,
             s.controller.period_s, s.simulation.t_final_s);
  fmt::print("Assumptions (measured on [0, {}] s):\n", s.simulation.t_final_s);
  fmt::print("  1  M  = {:.6g}   (max |x0|, |y0| on the leader's path)          {}\n", A.M.value, mark(A.M.pass));
  fmt::print("  2  ω̄  = {:.6g}   (sup|ω0| = {:.6g}, sup|ω̇0| = {:.6g})        {}\n", A.omega_bar.value,
             A.omega_bar.sup_omega0, A.omega_bar.sup_omega0_dot, mark(A.omega_bar.pass));
  if (std::isfinite(A.pe.T))
    fmt::print("  2  T  = {:.6g} s ({}),  μ = inf_(t≥0) ∫_t^(t+T) ω0² = {:.6g}   {}\n", A.pe.T,
               A.pe_window_from_scenario ? "analysis.pe_window" : "default 2π/ω̄", A.pe.value, mark(A.pe.pass));
  else
    fmt::print("  2  T  : none (ω0 = 0: no default 2π/ω̄),  μ = 0 for every T: not persistently exciting   {}\n",
               mark(A.pe.pass));
  if (!A.pe.pass && A.pe.value == 0.0)
    fmt::print("     without persistent excitation the lateral errors need not converge (the paper's point about PE)\n");
  if (A.spanning_tree) {
    fmt::print("  3  directed spanning tree rooted at the leader                        pass\n");
  } else {
    std::string ids;
    for (int i : A.unreachable) ids += (ids.empty() ? "" : ", ") + std::to_string(i);
    fmt::print("  3  no spanning tree: robots {} cannot be reached from the leader    FAIL\n", ids);
  }
  if (a.graph) {
    const auto& g = *a.graph;
    fmt::print("Graph (D = diag(ξ/η), η = H⁻¹1, ξ = H⁻ᵀ1):\n");
    fmt::print("  λ(H) =");
    for (Eigen::Index k = 0; k < g.eigenvalues_H.size(); ++k)
      fmt::print(" {:.5g}{:+.5g}i", g.eigenvalues_H[k].real(), g.eigenvalues_H[k].imag());
    fmt::print("\n  D = diag(");
    for (Eigen::Index k = 0; k < g.D.rows(); ++k) fmt::print("{}{:.6g}", k ? ", " : "", g.D(k, k));
    fmt::print(")\n  λmin(Q) = {:.6g}, λmin(D) = {:.6g}, λmax(D) = {:.6g}, ‖H‖ = {:.6g}, ‖DH‖ = {:.6g}\n",
               g.lambda_min_Q, g.lambda_min_D, g.lambda_max_D, g.norm_H, g.norm_DH);
  }
  if (!a.graph) fmt::print("Graph:\n  (empty: {})\n", why_empty(a, "graph"));
  if (!a.constants) fmt::print("Constants (Claim 1, Theorems 1–3):\n  (empty: {})\n", why_empty(a, "constants"));
  if (a.constants) {
    const auto& c = *a.constants;
    fmt::print("Constants (Claim 1, Theorems 1–3; smallest allowed γ and σ):\n");
    fmt::print("  ε = {:.6g}  γ = {:.6g}  C0 = {:.6g}  C̄0 = {:.6g}  C1 = {:.6g}  C2 = {:.6g}\n",
               c.epsilon, c.gamma, c.C0, c.C0bar, c.C1, c.C2);
    fmt::print("  C3 = {:.6g}  C4 = {:.6g}  C5 = {:.6g}  L3 = {:.6g}  σ = {:.6g}  h1 = {:.6g}  h2 = {:.6g}\n",
               c.C3, c.C4, c.C5, c.L3, c.sigma, c.h1, c.h2);
  }
  fmt::print("Sampling period:\n");
  if (a.sampling) {
    const auto& b = *a.sampling;
    fmt::print("  T1* = {:.6g} s  T2* = {:.6g} s  T* = min = {:.6g} s   (Theorem 3)\n", b.T1_star,
               b.T2_star, b.T_star);
    fmt::print("  T0 = {} s is {} by Theorem 3; ϱ(T0) = {:.6g}\n", s.controller.period_s,
               b.T0_admissible ? "admissible" : "NOT covered", b.rho);
  }
  if (!a.sampling && a.T1_star)
    fmt::print("  T1* = {:.6g} s   (Theorem 3, Step 1: needs only the graph and kω; T2*, T* need every assumption)\n",
               *a.T1_star);
  if (a.theta_limit)
    fmt::print("  θ-limit  = {:.6g} s   (exact: ρ(I − kω T0 H) < 1)\n", *a.theta_limit);
  if (a.sampling && a.theta_limit) fmt::print("  θ-limit / T* = {:.4g}\n", *a.theta_limit / a.sampling->T_star);
  if (!a.sampling && !a.T1_star && !a.theta_limit) fmt::print("  (empty: {})\n", why_empty(a, "sampling"));
  else if (!a.sampling) fmt::print("  T2*, T*: {}\n", why_empty(a, "sampling"));
  if (a.kexp) {
    fmt::print("K-exponential bound (Theorem 2): r0 = {:.6g}, M0(r0) = {:.6g}, C3 = {:.6g}\n",
               a.kexp->r0, a.kexp->M0, a.kexp->C3);
    if (std::isinf(a.kexp->M0))
      fmt::print("  M0(r0) overflows a double (δ2 grows like exp(c·r0²), δ2 = {:.3g}): the bound is vacuous here\n",
                 a.kexp->delta2);
  } else {
    fmt::print("K-exponential bound (Theorem 2):\n  (empty: {})\n", why_empty(a, "kexp"));
  }
}

/// The empirical limit's part of the report, once the search has ended.
void print_empirical(const analysis::ScenarioAnalysis& a) {
  fmt::print("Empirical sampling limit (simulations):\n");
  if (!a.empirical) {
    fmt::print("  (empty: {})\n", a.theta_limit ? a.empirical_absent : why_empty(a, "empirical"));
    return;
  }
  const analysis::EmpiricalLimit& e = *a.empirical;
  if (e.found) {
    fmt::print("  empirical limit = {:.6g} s (fails at {:.6g} s; {} simulations, {:.2g} s of CPU)\n"
               "    criterion: from the scenario's initial state over [0, t_final] the sampled loop\n"
               "    does not diverge and ends with max formation error < {:g}; bisection to {:g}%\n",
               e.limit_s, e.failing_s, e.trials.size(), e.cpu_s, e.options.criterion.converged_error,
               100 * e.options.relative_tolerance);
    if (a.sampling) fmt::print("  empirical / T* = {:.4g}\n", e.limit_s / a.sampling->T_star);
  } else {
    fmt::print("  no empirical limit: {}\n", e.reason);
  }
  if (!e.stopped.empty()) fmt::print("  {}\n", e.stopped);
}

/// sampling.csv of a list of trials (period,final_error,max_error,converged), by period.
void write_trials(const std::filesystem::path& folder, std::vector<analysis::PeriodTrial> trials) {
  std::sort(trials.begin(), trials.end(),
            [](const analysis::PeriodTrial& x, const analysis::PeriodTrial& y) { return x.period_s < y.period_s; });
  TextFile csv(folder / "sampling.csv");
  csv.write("period,final_error,max_error,converged\n");
  for (const analysis::PeriodTrial& t : trials)
    csv.write(csv_row(t.period_s, t.final_error, std::isfinite(t.max_error) ? t.max_error : HUGE_VAL, t.converged));
  csv.close();
}

void write_sampling_json(const Scenario& s, const analysis::ScenarioAnalysis& a, const std::filesystem::path& folder) {
  using json = nlohmann::ordered_json;
  auto opt = [](bool has, double v) { return has && std::isfinite(v) ? json(v) : json(nullptr); };
  const bool found = a.empirical && a.empirical->found;
  write_json(folder / "sampling.json",
             {{"name", s.name},
              {"T_star", opt(a.sampling.has_value(), a.sampling ? a.sampling->T_star : 0)},
              {"theta_limit", opt(a.theta_limit.has_value(), a.theta_limit.value_or(0))},
              {"empirical_limit", opt(found, found ? a.empirical->limit_s : 0)}});
}

void make_folder(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) throw InputError({folder.string(), 0, "--out"}, "cannot create the folder: " + ec.message());
}

void write_sweep(const Scenario& s, const analysis::ScenarioAnalysis& a, const std::string& spec,
                 const std::filesystem::path& folder) {
  const auto [lo, hi, n] = parse_period_sweep(spec);
  make_folder(folder);
  ProgressBar bar("sweeping T0");
  std::vector<analysis::PeriodTrial> trials = sweep_periods(s, lo, hi, n, [&](std::size_t done, std::size_t total) {
    bar.update(static_cast<double>(done) / static_cast<double>(total));
  });
  bar.finish();
  write_trials(folder, std::move(trials));
  write_sampling_json(s, a, folder);
  fmt::print("sampling sweep: {} periods in [{}, {}] s written to {}\n", n, lo, hi,
             (folder / "sampling.csv").string());
}

/// The search's progress on a terminal (stderr), one line redrawn per trial; nothing on a pipe.
class SearchProgress {
 public:
  explicit SearchProgress(double budget_s) : enabled_(::isatty(STDERR_FILENO) == 1), budget_s_(budget_s) {}
  ~SearchProgress() { finish(); }
  void trial(const analysis::PeriodTrial& t) {
    if (!enabled_) return;
    ++tried_, cpu_s_ += t.cpu_s;
    if (t.converged) best_ = std::max(best_, t.period_s);
    const std::string best = best_ > 0 ? fmt::format("{:.4g} s", best_) : std::string("none yet");
    fmt::print(stderr, "\r\033[K  empirical search: {} periods tried (last {:.4g} s: {}), best so far {}, CPU {:.2g}/{:g} s",
               tried_, t.period_s, t.converged ? "converges" : t.diverged ? "diverges" : "does not converge", best,
               cpu_s_, budget_s_);
    std::fflush(stderr);
    drawn_ = true;
  }
  void finish() {
    if (drawn_) std::fputs("\r\033[K", stderr);
    drawn_ = false;
  }

 private:
  bool enabled_;
  double budget_s_;
  bool drawn_ = false;
  int tried_ = 0;
  double cpu_s_ = 0.0, best_ = 0.0;
};

int analyze(const AnalyzeArgs& args) {
  LoadOptions load;
  load.require_spanning_tree = false;  // a failed Assumption 3 is reported, not refused
  const Scenario s = load_scenario(args.scenario, load);
  check_analyze_request(s, args.force);  // what analyze refuses (cotrack/use/requests.hpp)
  if (!args.sweep.empty()) {  // bad input fails before the long work
    check_period_sweep(args.sweep, args.force);
  }
  if (!(args.empirical_budget_s > 0) || !std::isfinite(args.empirical_budget_s))
    throw InputError({"--empirical-budget", 0, "--empirical-budget"},
                     fmt::format("expected a positive number of CPU seconds, got {}", args.empirical_budget_s));
  const std::filesystem::path folder =
      args.out.empty() ? std::filesystem::path("cotrack-out") / s.name : std::filesystem::path(args.out);
  // The certificates first: no simulation, so they are printed and written before the search
  // starts, and kept whatever it does.
  analysis::AnalyzeOptions options;
  options.empirical_limit = false;
  analysis::ScenarioAnalysis a = analysis::analyze_scenario(s, options);
  const bool search = !args.no_empirical && a.theta_limit.has_value();
  if (search) a.empirical_absent = "the search had not ended when this file was written (interrupted?)";
  print_report(s, a);
  std::fflush(stdout);
  if (!args.json_path.empty()) write_json(args.json_path, analysis_json(s, a));
  if (search) {
    analysis::EmpiricalLimitOptions e;
    e.budget_cpu_s = args.empirical_budget_s;
    SearchProgress progress(e.budget_cpu_s);
    e.on_trial = [&](const analysis::PeriodTrial& t) { progress.trial(t); };
    analysis::add_empirical_limit(s, a, e);
    progress.finish();
  }
  print_empirical(a);
  if (!args.json_path.empty()) {
    write_json(args.json_path, analysis_json(s, a));
    fmt::print("report written to {}\n", args.json_path);
  }
  if (!args.sweep.empty()) {
    write_sweep(s, a, args.sweep, folder);
  } else if (args.plot && (!a.empirical || a.empirical->trials.empty())) {
    fmt::print(stderr, "cotrack: --plot: no period was simulated (give --sweep-period, or let the search run)\n");
    return 0;
  } else if (args.plot) {
    // The figure of the search's own trials (sampling.csv as --sweep-period writes it).
    make_folder(folder);
    write_trials(folder, a.empirical ? a.empirical->trials : std::vector<analysis::PeriodTrial>{});
    write_sampling_json(s, a, folder);
    fmt::print("sampling trials written to {}\n", (folder / "sampling.csv").string());
  }
  if (args.plot) render_module("cotrack.plot.sampling_cli", folder);
  return 0;
}

}  // namespace

Action add_analyze_command(CLI::App& app) {
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "Evaluate the paper's assumptions and certificates for a scenario: M, ω̄, the PE\n"
      "window T and μ, the spanning tree; D, Q and the spectral norms; every constant of\n"
      "Claim 1 and Theorems 1–3; the admissible sampling period T* = min(T1*, T2*); the exact\n"
      "limit of the heading subsystem; and the empirical limit of the whole sampled loop,\n"
      "found by bisection over simulations. With no SCENARIO, the paper's example.\n\n"
      "Examples:\n"
      "  cotrack analyze\n"
      "  cotrack analyze scenarios/paper.yaml --json report.json\n"
      "  cotrack analyze --sweep-period 0.01:2:40 --out results/paper --plot\n\n"
      "The certificates are printed (and --json written) before any simulation; the empirical\n"
      "search is bounded by --empirical-budget. Exit status: 0 the report was made (also when an\n"
      "assumption fails or no period meets the convergence criterion: the report says so),\n"
      "1 internal error, 2 bad input (docs/analysis.md).");
  add_scenario_options(cmd, args->scenario);
  cmd->add_option("--json", args->json_path, "Also write the report as JSON to FILE")->type_name("FILE");
  cmd->add_option("--sweep-period", args->sweep,
                  "Run the sampled law at N periods spaced logarithmically in [A, B] and write "
                  "DIR/sampling.csv (period,final_error,max_error,converged) and DIR/sampling.json")
      ->type_name("A:B:N");
  cmd->add_option("--out", args->out, "Folder for --sweep-period (default cotrack-out/<name>)");
  cmd->add_flag("--no-empirical", args->no_empirical, "Skip the bisection for the empirical limit");
  cmd->add_option("--empirical-budget", args->empirical_budget_s,
                  "CPU seconds for the whole empirical search (default 5): a period whose run is estimated "
                  "to cost more than what remains is not started, and the report says where it stopped")
      ->type_name("S");
  cmd->add_flag("--plot", args->plot,
                "Draw the sampling figure (DIR/sampling.png, .svg) of --sweep-period, or of the search's own "
                "trials (written to DIR/sampling.csv)");
  cmd->add_flag("--force", args->force, "Analyse even above the limit on the leader's turning (docs/reliability.md)");
  return [args] { return analyze(*args); };
}

}  // namespace cotrack::cli
