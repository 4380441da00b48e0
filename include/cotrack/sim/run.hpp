#pragma once
// One run contract for both engines: what a run of a scenario gives back, whoever computes it.
//
// cotrack has two engines for the closed loop (CL-00) / (SP-CL-00):
//
// - the general simulator (sim/closed_loop.hpp): every law (cont-00), (cont-000), the naive
//   hold, Kanayama's (K2)/(K4), every imperfection, triggers and drives, integrated by
//   Dormand–Prince at the scenario's tolerances;
// - the fleet engine (sim/fleet_engine.hpp): the sampled-data laws (cont-000) and the naive
//   hold on a static graph, interval by interval in closed form for the heading (1) and by
//   a Gauss–Lobatto quadrature for the position (2), at rounding level while no robot turns
//   more than about 0.5 rad against the leader within one interval (docs/performance.md).
//
// Both are driven here through one contract:
//
// - ONE schedule. Outputs come at the scenario's output times t_j = min(j·Δ_out, t_final),
//   j = 0 … ⌊t_final/Δ_out + 1e-9⌋ (simulation.output_period), as the general simulator has
//   always written them (OutputSchedule, sim/output_schedule.hpp, for both). The fleet engine samples at t_k = k·T0 (k < K) and t_K = t_final
//   (sim/sampling_grid.hpp); it reports the samples that are output times, so it can take a
//   run only if every output time is, bit for bit, one of its sampling instants. At an output
//   time that is a sampling instant both report the state with the feedback latched there.
// - ONE observer, RunObserver, a Sample (sim/run_contract.hpp): world poses (offsets added
//   back; the fleet engine unshifts its own, but at t = 0 reports the scenario's initial
//   poses as given, as the general simulator does), shifted poses, the applied and the commanded
//   (v, ω), leader first.
// - ONE outcome. A run finishes, or diverges at t: it broke the one divergence rule
//   (sim/divergence.hpp: a state not finite, or the max formation error E above the
//   scenario's simulation.divergence_bound), ran out of max_steps or the integrator's
//   tolerance failed — never an exception. The outputs before the divergence have been
//   delivered (and are kept by simulate_run); the state that broke the rule is not one of
//   them. diverged_at_s is where the engine found it: the general simulator at the integrator
//   step, the fleet engine at the sample (it looks at the state once per interval), so the
//   two may stop a few steps apart.
// - ONE result in memory, RunRecord (simulate_run): the output times and, row-major, the
//   poses and inputs of every node at each of them. stream_run gives the same samples to an
//   observer instead, in flat memory, for long runs written as they go (`cotrack run`).
//
// Which engine (choose_engine). `general` always takes the general simulator. `fleet` takes
// the fleet engine, or is an InputError naming the key that keeps it from running the
// scenario exactly: controller.law (the continuous law and Kanayama's), controller.trigger,
// drive, network.compensation, clocks, graph.schedule (fleet_engine_refusal), and
// simulation.output_period when an output time is not a sampling instant. `automatic` takes
// the fleet engine unless one of those keys stands in the way, or the network has a delay or
// loss: the fleet engine then counts the traffic in total only, where `cotrack run` reports
// it per node (its summary.json), so the general simulator keeps those runs. EngineChoice::why
// says what kept the fleet engine out.
//
// Exactness. With `general` every number is the general simulator's, bit for bit as before
// this contract (`cotrack run --engine general` writes the files it always wrote). Where
// `automatic` takes the fleet engine the two differ by the integrators' own errors only
// (the general simulator's tolerance 1e-12 per step against the quadrature's rounding
// level): on the paper scenario the largest difference of any pose component over 100 s is
// 3.5e-12, against the scale K·(abs + rel·max|x|) = 2e-7 that the error control would allow
// at one step per interval (tests/sim/run_test.cpp asserts the scale; docs/performance.md).

#include <cmath>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cotrack/model/pose.hpp"
#include "cotrack/sim/leader_track.hpp"
#include "cotrack/sim/run_contract.hpp"  // Sample, NodeTraffic, SimulationReport
#include "cotrack/sim/scenario.hpp"

namespace cotrack {

enum class Engine { automatic, general, fleet };

/// "auto", "general", "fleet".
const char* engine_name(Engine engine) noexcept;
/// The inverse of engine_name; nothing for any other text.
std::optional<Engine> parse_engine(std::string_view text);

struct EngineChoice {
  Engine engine = Engine::general;  ///< general or fleet, never automatic
  /// Never empty: "--engine general: asked for", "--engine fleet: asked for", kFleetTakenWhy
  /// (auto took the fleet engine), or "key: reason" auto did not take it.
  std::string why;
};

/// EngineChoice::why when `auto` takes the fleet engine.
inline constexpr std::string_view kFleetTakenWhy =
    "auto: the fleet engine runs this scenario exactly (a sampled law on a static graph, no trigger, drive, "
    "compensation, clocks, delay or loss, every output time a sampling instant)";

/// The engine a run of `scenario` takes when `requested` is asked for (rule above). Requested
/// `fleet` on a scenario the fleet engine cannot run exactly: InputError naming the
/// scenario's file and the key.
EngineChoice choose_engine(const Scenario& scenario, Engine requested);

struct RunOptions {
  Engine engine = Engine::automatic;
  /// Called now and then with the fraction of simulated time done, in [0, 1] (at every
  /// output, and every 4096 integrator steps or 1024 fleet intervals). It may throw to stop
  /// the run: the exception leaves stream_run / simulate_run as it is (that is how Ctrl-C and
  /// KeyboardInterrupt stop a run).
  std::function<void(double)> progress;
  /// The run diverges after this many integrator steps (the fleet engine: intervals).
  std::size_t max_steps = static_cast<std::size_t>(-1);
  int threads = 1;  ///< fleet engine threads (same bits for any count)

  // Beyond the common contract, for studies (study/sweep.cpp):
  /// Outputs at the leader's sampling instants t_k = k·T0 (k < K) and t_final instead of the
  /// scenario's output times (a sampled law only; std::invalid_argument for the continuous).
  bool outputs_at_samples = false;
  /// The fleet engine's leader, shared by many runs of one scenario (period, t_final must be
  /// the scenario's); null: the engine steps its own.
  std::shared_ptr<const LeaderTrack> leader_track;
};

struct RunOutcome {
  bool diverged = false;
  double diverged_at_s = NAN;  ///< when diverged: where the engine found it
  std::string message;         ///< when diverged: what happened, one sentence
};

/// The one observer type: called at every output time, world poses, both engines.
using RunObserver = std::function<void(const Sample&)>;

struct RunStream {
  EngineChoice engine;
  RunOutcome outcome;
  /// The network's traffic (per node and in total); empty when the run diverged. The fleet
  /// engine on a delayed or lossy network knows the totals only (nodes is then empty).
  SimulationReport network;
  /// The fleet engine: the largest angle a robot turned against the leader within one
  /// interval (FleetEngine::max_turn_per_interval; its quadrature is at rounding level below
  /// about 0.5 rad). 0 for the general simulator.
  double fleet_max_turn_rad = 0.0;
};

/// The time of a run's last output, known before it starts and the same for both engines:
/// t_final with outputs_at_samples (the sampling grid ends at t_K = t_final), else the last
/// output time min(j·Δ_out, t_final), j = ⌊t_final/Δ_out + 1e-9⌋ — below t_final when t_final
/// is not a multiple of Δ_out. A run that diverges stops before it. (The horizon of the run
/// metrics, analysis/run_metrics.hpp.)
double last_output_time(const Scenario& scenario, bool outputs_at_samples = false);

/// Runs the scenario, calling `observer` at each output time (streaming: memory stays flat
/// on long runs). Bad input and a refused engine are InputError; a divergence is the outcome.
RunStream stream_run(const Scenario& scenario, const RunObserver& observer, const RunOptions& options = {});

/// Everything in memory, row-major: sample j, node n at [j * nodes + n].
struct RunRecord {
  std::vector<double> t;            ///< n output times (the scenario's output schedule)
  int nodes = 0;                    ///< N + 1, leader first
  std::vector<Pose> poses;          ///< n × nodes world poses
  std::vector<Velocity> inputs;     ///< n × nodes applied (v, ω)
  std::vector<Velocity> commanded;  ///< n × nodes the laws' commands
  EngineChoice engine;
  RunOutcome outcome;
  SimulationReport network;
  double fleet_max_turn_rad = 0.0;  ///< as RunStream's
};

RunRecord simulate_run(const Scenario& scenario, const RunOptions& options = {});

}  // namespace cotrack
