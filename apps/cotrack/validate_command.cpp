// `cotrack validate`: check a scenario file and say what it describes.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <string>
#include <vector>

#include "budget.hpp"
#include "commands.hpp"
#include "cotrack/analysis/certificates.hpp"
#include "cotrack/analysis/drive_metrics.hpp"
#include "cotrack/io/body_report.hpp"

namespace cotrack::cli {
namespace {

std::string seconds_range(const UniformRange& r, const char* unit) {
  return r.constant() ? fmt::format("{} {}", r.lo, unit)
                      : fmt::format("uniform in [{}, {}) {}", r.lo, r.hi, unit);
}

/// "min" or "min..max" over the robots.
template <typename F>
std::string spread(const std::vector<RobotClock>& clocks, F value) {
  double lo = value(clocks.front()), hi = lo;
  for (const RobotClock& c : clocks) lo = std::min(lo, value(c)), hi = std::max(hi, value(c));
  return lo == hi ? fmt::format("{:.6g}", lo) : fmt::format("{:.6g}..{:.6g}", lo, hi);
}

/// The imperfections that are on, one line each; nothing for the ideal loop.
void print_imperfections(const Scenario& s) {
  const Imperfections& m = s.imperfections;
  if (m.ideal()) return;
  fmt::print("  imperfections (seed {}):\n", s.seed);
  const NetworkSpec& n = m.network;
  if (!n.ideal()) {
    std::vector<std::string> parts;
    if (n.has_delay()) parts.push_back("delay " + seconds_range(n.delay_s, "s") + " per message");
    if (n.loss_model == LossModel::bernoulli)
      parts.push_back(fmt::format("loss {} per message (Bernoulli)", n.loss_probability));
    if (n.loss_model == LossModel::gilbert_elliott) {
      const GilbertElliott& g = n.gilbert_elliott;
      parts.push_back(fmt::format("loss Gilbert-Elliott per edge (p_gb {}, p_bg {}, loss good {}, bad {})",
                                  g.p_gb, g.p_bg, g.loss_good, g.loss_bad));
    }
    if (n.compensation == Compensation::leader) parts.push_back("compensation by the leader's motion");
    fmt::print("    network   {}\n", fmt::join(parts, "; "));
  }
  if (m.noise.any())
    fmt::print("    sensing   noise σ x {} m, y {} m, θ {} rad\n", m.noise.sigma_x, m.noise.sigma_y,
               m.noise.sigma_theta);
  if (!m.clocks.ideal()) {
    const auto& c = m.clocks.robots;
    fmt::print("    clocks    phase {} s, drift {} ppm, jitter {} s (over the {} robots)\n",
               spread(c, [](const RobotClock& r) { return r.phase_s; }),
               spread(c, [](const RobotClock& r) { return r.drift_ppm; }),
               spread(c, [](const RobotClock& r) { return r.jitter_s; }), c.size());
  }
  const GraphSchedule& g = m.schedule;
  if (!g.modes.empty()) {
    std::vector<std::string> starts, without_tree;
    for (std::size_t k = 0; k < g.modes.size(); ++k) {
      starts.push_back(fmt::format("{}", g.modes[k].from_s));
      if (!Digraph(s.num_robots(), g.modes[k].edges).has_spanning_tree_from_leader())
        without_tree.push_back(std::to_string(k));
    }
    fmt::print("    graph     {} mode{} from t = {} s{}; the edges above are their union\n", g.modes.size(),
               g.modes.size() == 1 ? "" : "s", fmt::join(starts, ", "),
               g.repeat_s ? fmt::format(", repeating every {} s", *g.repeat_s) : std::string());
    if (!without_tree.empty())
      fmt::print("              mode{} {} ha{} no spanning tree from the leader (allowed; the run reports "
                 "those intervals)\n",
                 without_tree.size() == 1 ? "" : "s", fmt::join(without_tree, ", "),
                 without_tree.size() == 1 ? "s" : "ve");
  }
  if (g.link_failures)
    fmt::print("    graph     every edge fails and recovers (Markov), mean up {} s, mean down {} s\n",
               g.link_failures->mean_up_s, g.link_failures->mean_down_s);
}

/// The robots' drives (one line per distinct base) and the body reports asked for.
void print_bodies(const Scenario& s) {
  std::vector<std::pair<const DriveSpec*, std::vector<int>>> bases;
  for (const RobotSpec& r : s.robots) {
    if (!r.drive) continue;
    const DriveSpec& d = *r.drive;
    auto same = [&](const auto& b) {
      const DriveSpec& e = *b.first;
      return e.wheel_radius_m == d.wheel_radius_m && e.axle_length_m == d.axle_length_m &&
             e.max_wheel_speed_rad_s == d.max_wheel_speed_rad_s && e.saturation == d.saturation && e.preset == d.preset;
    };
    const auto it = std::find_if(bases.begin(), bases.end(), same);
    if (it == bases.end()) bases.push_back({&d, {r.id}});
    else it->second.push_back(r.id);
  }
  for (const auto& [d, ids] : bases) {
    fmt::print("  drive     robot{} {}: {}wheel radius {} m, axle {} m, wheels up to {:.6g} rad/s ({}): at most {:.4g} m/s "
               "straight, {:.4g} rad/s in place\n",
               ids.size() == 1 ? "" : "s", fmt::join(ids, ", "), d->preset.empty() ? "" : d->preset + ", ",
               d->wheel_radius_m, d->axle_length_m, d->max_wheel_speed_rad_s, saturation_name(d->saturation),
               d->max_speed(), d->max_turn_rate());
    const double need = leader_wheel_speed(s, *d);
    fmt::print("              the leader's own motion needs wheels up to {:.4g} rad/s, {:.0f} % of the limit\n", need,
               100 * need / d->max_wheel_speed_rad_s);
  }
  if (s.bodies.safety_radius_m)
    fmt::print("  safety    radius {} m: close approaches are distances < {} m (reported, not avoided)\n",
               *s.bodies.safety_radius_m, 2 * *s.bodies.safety_radius_m);
  if (s.bodies.arena)
    fmt::print("  arena     x in [{}, {}] m, y in [{}, {}] m (time outside reported)\n", s.bodies.arena->x_min,
               s.bodies.arena->x_max, s.bodies.arena->y_min, s.bodies.arena->y_max);
}

int validate(const ScenarioArgs& args) {
  const Scenario s = load_scenario(args);  // every file error is an InputError (exit 2)
  fmt::print("{}: scenario '{}' is valid\n", s.source, s.name);
  const Pose& p0 = s.leader.initial_pose();
  fmt::print("  leader    pose ({}, {}, {}), v0(t) = {}, ω0(t) = {}\n", p0.x, p0.y, p0.theta,
             s.leader.v0_expression().text(), s.leader.omega0_expression().text());
  fmt::print("  robots    {}\n", s.num_robots());
  for (const RobotSpec& r : s.robots)
    fmt::print("    {:>3}  pose ({:.6g}, {:.6g}, {:.6g})  offset ({:.6g}, {:.6g})  hears {}\n",
               r.id, r.initial_pose.x, r.initial_pose.y, r.initial_pose.theta, r.offset.px,
               r.offset.py, [&] {
                 std::string list;
                 for (const InNeighbour& n : s.graph.in_neighbours(r.id))
                   list += (list.empty() ? "" : ", ") + (n.j == 0 ? std::string("leader") : std::to_string(n.j)) +
                           (n.weight == 1.0 ? "" : fmt::format(" (a={})", n.weight));
                 return list;
               }());
  fmt::print("  edges     {}\n", s.graph.edges().size());
  if (is_kanayama(s.controller.law))
    fmt::print("  law       {} (each robot hears the leader), kx = {}, ky = {}, kθ = {}", law_name(s.controller.law),
               s.controller.kanayama.kx, s.controller.kanayama.ky, s.controller.kanayama.ktheta);
  else
    fmt::print("  law       {}, kv = {}, kω = {}", law_name(s.controller.law), s.controller.gains.kv,
               s.controller.gains.komega);
  if (s.controller.law != Law::continuous && s.controller.law != Law::kanayama)
    fmt::print(", T0 = {} s", s.controller.period_s);
  if (const TriggerSpec& t = s.controller.trigger; !t.periodic())
    fmt::print("\n  trigger   broadcast when |(θ, x̃) − prediction| > {} + {}·exp(−{}·t), predictor {} (docs/trigger.md)",
               t.c0, t.c1, t.alpha, t.predictor == TriggerPredictor::leader ? "leader" : "hold");
  fmt::print("\n  run       t_final = {} s, outputs every {} s, tolerances abs {} rel {}\n",
             s.simulation.t_final_s, s.simulation.output_period_s, s.simulation.abs_tolerance,
             s.simulation.rel_tolerance);
  print_imperfections(s);
  print_bodies(s);
  if (const auto demand = leader_demand(s)) fmt::print(stderr, "cotrack: {}\n", leader_demand_warning(*demand));

  // Assumptions that can be checked without simulating.
  fmt::print("Checks without simulating:\n");
  fmt::print("  Assumption 3 (directed spanning tree rooted at the leader): holds{}\n",
             s.imperfections.schedule.modes.empty() ? "" : " for the union of the modes");
  if (s.num_robots() > Limits::max_dense_robots) {
    fmt::print("  eigenvalues of H, heading limit: not computed for {} robots (dense O(N^3) decompositions, "
               "above {} robots; docs/reliability.md)\n",
               s.num_robots(), Limits::max_dense_robots);
    fmt::print("  Assumptions 1–2 (bounded leader, PE ω0) need the leader's path: see `cotrack analyze`\n");
    return 0;
  }
  const Eigen::MatrixXd H = s.graph.H();
  const Eigen::VectorXcd lambda = H.eigenvalues();
  double min_re = lambda.real().minCoeff();
  fmt::print("  eigenvalues of H: ");
  for (Eigen::Index k = 0; k < lambda.size(); ++k)
    fmt::print("{}{:.6g}{:+.6g}i", k ? ", " : "", lambda[k].real(), lambda[k].imag());
  fmt::print("\n  min Re λ(H) = {:.6g} > 0: H is a nonsingular M-matrix\n", min_re);
  if (s.controller.law == Law::sampled || s.controller.law == Law::naive_hold) {
    // θ̄ subsystem of (SP-CL-01): θ̄_{k+1} = (I − kω T0 H) θ̄_k, stable iff T0 < min 2Reλ/(kω|λ|²).
    const double limit = analysis::theta_limit(H, s.controller.gains.komega);
    fmt::print("  heading subsystem stable for T0 < {:.6g} s: T0 = {} s {}\n", limit,
               s.controller.period_s, s.controller.period_s < limit ? "ok" : "VIOLATES IT");
  }
  fmt::print("  Assumptions 1–2 (bounded leader, PE ω0) need the leader's path: see `cotrack analyze`\n");
  return 0;
}

}  // namespace

Action add_validate_command(CLI::App& app) {
  auto args = std::make_shared<ScenarioArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "Check a scenario file and print what it describes: robots, edges, law, and the\n"
      "assumptions that can be checked without simulating.\n\n"
      "Example:\n  cotrack validate scenarios/paper.yaml");
  add_scenario_options(cmd, *args, {.required = true});
  return [args] { return validate(*args); };
}

}  // namespace cotrack::cli
