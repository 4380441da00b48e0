#pragma once
// Random scenarios for the property tests (tests/use/random_scenarios_test.cpp in process,
// tests/cli/random_scenarios_cli_test.cpp through the command line): a seeded generator of
// small scenario files — 1 to 4 robots, horizons of 1 to 12 s — that roam the format's main
// axes: the four laws, constant and time-varying leaders, random digraphs (most with a
// spanning tree from the leader, some without), offsets, gains, sampling periods from 0.01 s
// to 3 s (many beyond the θ-limit, so many runs diverge), divergence bounds from 5 to 1e6,
// absolute and relative thresholds.

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cotrack/random/splitmix.hpp"

namespace cotrack::test {

struct RandomScenario {
  std::string yaml;
  std::string law;
  bool spanning_tree = true;  ///< whether every robot is reachable from the leader (else: bad input)
  int robots = 0;
};

inline RandomScenario random_scenario(std::uint64_t seed) {
  SplitMix64 rng(derive_seed(seed, 0x5C3E));
  auto u = [&](double a, double b) { return a + (b - a) * rng.uniform(); };
  auto pick = [&](int n) { return static_cast<int>(rng.below(static_cast<std::uint64_t>(n))); };
  RandomScenario out;
  const int n = 1 + pick(4);
  out.robots = n;
  const double r = rng.uniform();
  out.law = r < 0.55 ? "sampled" : r < 0.7 ? "naive-hold" : r < 0.85 ? "continuous" : "kanayama";

  std::string y = fmt::format("name: random-{}\n", seed);
  const double v0 = u(0.3, 2.5), w0 = u(-0.8, 0.8);
  const std::string v = pick(2) ? fmt::format("\"{}\"", v0)
                                : fmt::format("\"{} + {}*sin({}*t)\"", v0, u(0, 0.9) * v0, u(0.1, 1.5));
  const std::string w = pick(2) ? fmt::format("\"{}\"", w0)
                                : fmt::format("\"{} + {}*cos({}*t)\"", w0, u(0.05, 0.6), u(0.1, 1.5));
  const double lx = u(-5, 5), ly = u(-5, 5), lt = u(-3.14, 3.14);
  y += fmt::format("leader: {{pose: [{}, {}, {}], v: {}, omega: {}}}\nrobots:\n", lx, ly, lt, v, w);
  for (int i = 1; i <= n; ++i) {
    const bool zero_offset = pick(5) == 0;
    y += fmt::format("  - {{id: {}, pose: [{}, {}, {}], offset: [{}, {}]}}\n", i, lx + u(-3, 3), ly + u(-3, 3),
                     u(-3.14, 3.14), zero_offset ? 0.0 : u(-3, 3), zero_offset ? 0.0 : u(-3, 3));
  }
  // A random tree from the leader (robot i's parent among 0..i-1), and random extra edges; one
  // scenario in twelve loses the tree's edge into a robot, which the leader may then not reach.
  std::vector<std::vector<bool>> edge(n + 1, std::vector<bool>(n + 1, false));
  const bool cut = pick(12) == 0;
  const int cut_robot = 1 + pick(n);
  for (int i = 1; i <= n; ++i)
    if (!(cut && i == cut_robot)) edge[pick(i)][i] = true;
  for (int a = 0; a <= n; ++a)
    for (int b = 1; b <= n; ++b)
      if (a != b && rng.uniform() < 0.25) edge[a][b] = true;
  // Reachability from the leader, to know what the loader must say.
  std::vector<bool> seen(n + 1, false);
  seen[0] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (int a = 0; a <= n; ++a)
      for (int b = 1; b <= n; ++b)
        if (seen[a] && edge[a][b] && !seen[b]) seen[b] = grew = true;
  }
  for (int i = 1; i <= n; ++i) out.spanning_tree = out.spanning_tree && seen[i];
  y += "graph:\n  edges:\n";
  bool any = false;
  for (int a = 0; a <= n; ++a)
    for (int b = 1; b <= n; ++b)
      if (edge[a][b]) y += fmt::format("    - [{}, {}, {}]\n", a, b, u(0.2, 3)), any = true;
  if (!any) y += "    []\n";

  const double period = std::exp(u(std::log(0.01), std::log(3.0)));
  const double t_final = u(1, 12);
  y += fmt::format("controller:\n  law: {}\n  kv: {}\n  komega: {}\n", out.law, u(0.2, 3), u(0.1, 2));
  if (out.law != "continuous" && (out.law != "kanayama" || pick(2))) y += fmt::format("  period: {}\n", period);
  if (out.law == "kanayama") y += fmt::format("  ky: {}\n  ktheta: {}\n", u(0.2, 4), u(0.5, 3));
  const double output_period = out.law == "continuous" ? u(0.02, 0.5) : pick(3) ? period : u(0.02, 0.5);
  const double bounds[] = {5, 50, 1e3, 1e6};
  y += fmt::format("simulation:\n  t_final: {}\n  output_period: {}\n  divergence_bound: {}\n"
                   "  tolerances: {{abs: 1e-9, rel: 1e-9}}\n", t_final, std::min(output_period, t_final), bounds[pick(4)]);
  if (pick(2)) y += fmt::format("analysis:\n  threshold: {{relative: {}}}\n", u(0.005, 0.2));
  else y += fmt::format("analysis:\n  threshold: {}\n", std::exp(u(std::log(1e-4), std::log(0.5))));
  out.yaml = y;
  return out;
}

}  // namespace cotrack::test
