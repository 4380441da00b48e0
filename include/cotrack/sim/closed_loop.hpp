#pragma once
// Closed-loop simulation of the leader (re-01) and N followers (mb-01) under one of the
// per-robot laws of control/laws.hpp, on the graph of the scenario.
//
// State: the world poses of the leader and the followers, stacked as
// [x0 y0 θ0  x1 y1 θ1  …  xN yN θN]; headings are not wrapped. Each robot shares its
// offset-shifted pose (Remark 1) with its out-neighbours (sim/fleet_views.hpp), so the
// laws only ever see shifted poses; the shift is constant, so the shifted robot is again
// a unicycle.
//
// Continuous law (CL-00): one smooth ODE, integrated by Boost.Odeint's dense-output
// Dormand–Prince 5(4) with error control (abs/rel tolerances of the scenario); outputs are
// interpolated at t_j = j·Δ_out, so the output grid does not change the trajectory.
//
// Sampled-data laws (SP-CL-00): a hybrid system. At each sampling instant t_k = k·T0
// (computed as k*period, never accumulated) every robot latches its consensus feedback
// from the fleet state; on [t_k, t_{k+1}) the right-hand side is smooth again and is
// integrated by the error-controlled Dormand–Prince stepper, stopping exactly at each
// output time inside the interval and exactly at t_{k+1} (the stepper's FSAL memory is
// reset there, since the right-hand side jumps).
//
// Every command is computed by calling the per-robot law on that robot's LocalView: the
// same functions a network runtime calls.

#include <cmath>
#include <cstddef>
#include <functional>
#include <span>
#include <stdexcept>
#include <vector>

#include "cotrack/model/pose.hpp"
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

/// What the simulator reports at each output time. Index 0 is the leader, 1..N followers.
struct Sample {
  double t = 0.0;
  std::span<const Pose> poses;          ///< world-frame poses (offsets added back)
  std::span<const Pose> shifted_poses;  ///< offset-shifted poses (leader unshifted)
  std::span<const Velocity> inputs;     ///< (v, ω) in effect from t on (leader: v0(t), ω0(t))
};

struct SimulationOptions {
  /// Called now and then with the fraction of simulated time done, in [0, 1].
  std::function<void(double)> progress;
  /// Stop with SimulationDiverged when any |state component| exceeds this (default: never).
  /// Studies of large sampling periods use it: a diverging loop turns ever faster and would
  /// otherwise cost ever more steps.
  double max_abs_state = HUGE_VAL;
  /// Stop with SimulationDiverged after this many integrator steps (default: never).
  std::size_t max_steps = static_cast<std::size_t>(-1);
};

/// Thrown when the state stops being finite or the integrator cannot meet its tolerance.
class SimulationDiverged : public std::runtime_error {
 public:
  SimulationDiverged(double t, const std::string& what)
      : std::runtime_error(what), t_(t) {}
  double time() const noexcept { return t_; }

 private:
  double t_;
};

/// Simulates the scenario from t = 0 to t_final, calling `on_output` at every output time
/// t_j = j·output_period ≤ t_final (j = 0, 1, …).
void simulate(const Scenario& scenario, const std::function<void(const Sample&)>& on_output,
              const SimulationOptions& options = {});

/// World-frame poses (leader first) at time t (t_final and output period are overridden).
std::vector<Pose> simulate_poses_at(const Scenario& scenario, double t);

}  // namespace cotrack
