#pragma once
// Closed-loop simulation of the leader (re-01) and N followers (mb-01) under one of the
// per-robot laws of control/laws.hpp, on the graph of the scenario.
//
// State: the world poses of the leader and the followers, stacked as
// [x0 y0 θ0  x1 y1 θ1  …  xN yN θN]; headings are not wrapped. Each robot shares its
// offset-shifted pose (Remark 1) with its out-neighbours' controllers (shifted here from the
// world pose by shift_by_offset at the send), so the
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
// Every robot is a RobotController (control/robot_controller.hpp), the object a network
// runtime runs: at its sample it broadcasts its measured shifted pose, receives what the
// channel (sim/channel.hpp) delivers, latches, and commands until its next sample.
//
// Imperfections (sim/imperfections.hpp) make the sampled loop an event-driven one: each robot
// samples on its own clock (sim/sample_clock.hpp), messages arrive after a delay or not at
// all, the graph changes with time (sim/active_graph.hpp). At an instant τ the simulator
// (1) lets every node whose sample falls at τ broadcast, through the channel, (2) delivers
// every message that has arrived by τ, (3) lets those nodes latch, then (4) emits an output
// at τ if there is one; the integrator restarts at every sample (the right-hand side jumps).
// With no imperfection the instants are t_k = k·T0 for every robot and the run is the paper's
// loop, bit for bit as before the controller object existed (the stored digests of
// IdealNetwork.PaperOutputsAreTheStoredDigests, tests/sim/imperfections_test.cpp).
//
// Event-triggered broadcasting (`controller.trigger`, control/trigger.hpp): at its sample a
// robot asks its controller whether (T1) holds; if not, nothing goes on the network and its
// receivers latch the prediction (T2)/(T3) of what they hold. The `leader` predictor is the
// controllers' delay compensation (the same advance along the leader's motion).
//
// Differential-drive bases (RobotSpec::drive, model/drive.hpp): the plant saturates. At every
// instant robot i applies sat_i(u_i(t)), u_i(t) its law's command (between samples the latched
// feedback plus v0(t), ω0(t)), so the right-hand side the integrator sees is (mb-01) under the
// saturated command. The law's command itself is unchanged (Sample::commanded). The saturated
// right-hand side is continuous but has kinks where a wheel reaches its limit. Between two
// events of the sampled law the commands are functions of t alone, so the sampled loop finds
// its kinks and restarts the stepper there; the continuous law's kinks depend on the state and
// are crossed by the error control alone (both accuracies are measured in
// tests/sim/drive_test.cpp and stated in docs/drive.md). The leader is never saturated.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <functional>
#include <span>
#include <stdexcept>
#include <vector>

#include "cotrack/model/pose.hpp"
#include "cotrack/sim/run_contract.hpp"  // Sample, NodeTraffic, SimulationReport
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

struct SimulationOptions {
  /// Called now and then with the fraction of simulated time done, in [0, 1]: at every
  /// output and every 4096 integrator steps. It may throw to stop the run.
  std::function<void(double)> progress;
  /// Stop with SimulationDiverged after this many integrator steps (default: never).
  std::size_t max_steps = static_cast<std::size_t>(-1);
  /// Outputs at the leader's sampling instants t_k = k·T0 (k < K) and t_final
  /// (sim/sampling_grid.hpp) instead of t_j = j·output_period: the schedule of studies that
  /// measure at the samples (study/sweep.cpp through sim/run.hpp). Sampled laws only.
  bool outputs_at_samples = false;
};

/// Thrown when the run breaks the divergence rule (sim/divergence.hpp: a state not finite, or
/// E above simulation.divergence_bound, checked at every output and accepted step), runs out
/// of max_steps, or the integrator cannot meet its tolerance.
class SimulationDiverged : public std::runtime_error {
 public:
  SimulationDiverged(double t, const std::string& what)
      : std::runtime_error(what), t_(t) {}
  double time() const noexcept { return t_; }

 private:
  double t_;
};

/// Simulates the scenario from t = 0 to t_final, calling `on_output` at every output time
/// of OutputSchedule::of(scenario, options.outputs_at_samples) (sim/output_schedule.hpp). std::invalid_argument if the continuous
/// law is asked to run with an imperfection (it has no sampling instants to delay or lose).
SimulationReport simulate(const Scenario& scenario, const std::function<void(const Sample&)>& on_output,
                          const SimulationOptions& options = {});

/// World-frame poses (leader first) at time t (t_final and output period are overridden).
std::vector<Pose> simulate_poses_at(const Scenario& scenario, double t);

}  // namespace cotrack
