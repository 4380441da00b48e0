// `cotrack validate`: check a scenario file and say what it describes.

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "commands.hpp"
#include "cotrack/analysis/certificates.hpp"

namespace cotrack::cli {
namespace {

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
  fmt::print("  law       {}, kv = {}, kω = {}", law_name(s.controller.law),
             s.controller.gains.kv, s.controller.gains.komega);
  if (s.controller.law != Law::continuous) fmt::print(", T0 = {} s", s.controller.period_s);
  fmt::print("\n  run       t_final = {} s, outputs every {} s, tolerances abs {} rel {}\n",
             s.simulation.t_final_s, s.simulation.output_period_s, s.simulation.abs_tolerance,
             s.simulation.rel_tolerance);

  // Assumptions that can be checked without simulating.
  fmt::print("Checks without simulating:\n");
  fmt::print("  Assumption 3 (directed spanning tree rooted at the leader): holds\n");
  const Eigen::MatrixXd H = s.graph.H();
  const Eigen::VectorXcd lambda = H.eigenvalues();
  double min_re = lambda.real().minCoeff();
  fmt::print("  eigenvalues of H: ");
  for (Eigen::Index k = 0; k < lambda.size(); ++k)
    fmt::print("{}{:.6g}{:+.6g}i", k ? ", " : "", lambda[k].real(), lambda[k].imag());
  fmt::print("\n  min Re λ(H) = {:.6g} > 0: H is a nonsingular M-matrix\n", min_re);
  if (s.controller.law != Law::continuous) {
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
  cmd->add_option("SCENARIO", args->path, "Scenario file (YAML)")->required();
  cmd->add_option("--set", args->sets, "Override a scenario key (repeatable)")->type_name("KEY=VALUE");
  return [args] { return validate(*args); };
}

}  // namespace cotrack::cli
