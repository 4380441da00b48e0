#pragma once
// Scenarios of the drive tests: a fleet given one differential drive, one robot behind a
// leader on a straight line, and the test's wheels.

#include <optional>

#include "cotrack/sim/scenario.hpp"

namespace cotrack::testing {

inline Scenario with_drive(Scenario s, const DriveSpec& d) {
  for (RobotSpec& r : s.robots) r.drive = d;
  return s;
}

/// One robot on the leader's pose, the leader on the x axis with v0 = `v0`, ω0 = 0.
inline Scenario straight_line(Law law, const char* v0, double t_final, double period) {
  return Scenario{"line",
                  LeaderReference({0, 0, 0}, Expression::of_time(v0, {"test", 0, "leader.v"}),
                                  Expression::of_time("0", {"test", 0, "leader.omega"})),
                  {{1, {0, 0, 0}, {0, 0}, std::nullopt}},
                  Digraph(1, {{0, 1, 1.0}}),
                  ControllerSpec{law, Gains{1.0, 0.5}, period},
                  SimulationSpec{t_final, period, 1e-12, 1e-12},
                  AnalysisSpec{},
                  Imperfections{},
                  0,
                  "test",
                  RuntimeSpec{},
                  BodiesSpec{}};
}

// r = 0.1 m, L = 0.5 m: the wheels' limit m gives v_max = 0.1·m.
inline DriveSpec wheels(double max_wheel_speed, Saturation s = Saturation::clip) { return {0.1, 0.5, max_wheel_speed, s, ""}; }

}  // namespace cotrack::testing
