#pragma once
// The paper's numerical example (Section IV, Table I) built in code, so the model/sim
// tests do not depend on the io layer. scenarios/paper.yaml says the same; a test in
// tests/io checks that the two agree.

#include <cmath>
#include <numbers>

#include "cotrack/sim/scenario.hpp"

namespace cotrack::testing {

inline constexpr const char* kPaperV0 = "4 + 1/sqrt(100*t + 200)";
inline constexpr const char* kPaperOmega0 = "0.8 - 1/sqrt(400*t + 800)";

/// kPaperOmega0 in closed form, ω0(t) = 0.8 − (400t + 800)^(−1/2), and its derivative.
inline double paper_omega0(double t) { return 0.8 - 1.0 / std::sqrt(400.0 * t + 800.0); }
inline double paper_omega0_dot(double t) { return 200.0 * std::pow(400.0 * t + 800.0, -1.5); }

inline Scenario paper_scenario(Law law, const char* v0 = kPaperV0, const char* omega0 = kPaperOmega0) {
  constexpr double pi = std::numbers::pi;
  Scenario s{
      "paper",
      LeaderReference({0.0, -6.25, 0.0}, Expression::of_time(v0, {"test", 0, "leader.v"}),
                      Expression::of_time(omega0, {"test", 0, "leader.omega"})),
      {{1, {-0.33, -0.4, -pi / 6}, {-1, 0}, std::nullopt},
       {2, {0.92, 0.2, pi / 3}, {0, 1}, std::nullopt},
       {3, {-0.15, 0.88, 2 * pi / 3}, {1, 0}, std::nullopt},
       {4, {-1.18, 1.0, pi / 2}, {0, -1}, std::nullopt}},
      Digraph(4, {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 1, 1.0}, {1, 3, 1.0}}),
      ControllerSpec{law, Gains{1.0, 0.5}, 0.04},
      SimulationSpec{100.0, 0.04, 1e-12, 1e-12},
      AnalysisSpec{},
      Imperfections{},
      0,
      "tests/support/paper_scenario.hpp",
      RuntimeSpec{},
      BodiesSpec{}};
  return s;
}

}  // namespace cotrack::testing
