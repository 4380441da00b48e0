#include "cotrack/sim/run.hpp"

#include <algorithm>
#include <span>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "cotrack/error.hpp"
#include "cotrack/sim/closed_loop.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/sim/output_schedule.hpp"
#include "cotrack/sim/sampling_grid.hpp"

namespace cotrack {

const char* engine_name(Engine engine) noexcept {
  switch (engine) {
    case Engine::automatic: return "auto";
    case Engine::general: return "general";
    case Engine::fleet: return "fleet";
  }
  return "auto";
}

std::optional<Engine> parse_engine(std::string_view text) {
  for (Engine e : {Engine::automatic, Engine::general, Engine::fleet})
    if (text == engine_name(e)) return e;
  return std::nullopt;
}

namespace {

/// Whether t is one of the fleet engine's sampling instants k·T0 < t_final, or t_final.
bool is_sampling_instant(double t, double period_s, double t_final_s) {
  if (t == t_final_s) return true;
  const double k = std::nearbyint(t / period_s);
  return k >= 0 && sample_time(static_cast<std::size_t>(k), period_s) == t;
}

/// What keeps the fleet engine from running the scenario exactly, or nothing.
std::optional<EngineRefusal> fleet_obstacle(const Scenario& s, bool outputs_at_samples) {
  if (s.controller.law == Law::continuous)
    return EngineRefusal{"controller.law",
                         "the fleet engine runs the sampled-data laws (sampled, naive-hold); the continuous law "
                         "(cont-00) has no sampling instants and needs the general simulator"};
  if (auto refusal = fleet_engine_refusal(s)) return refusal;
  if (!outputs_at_samples) {
    const double T0 = s.controller.period_s, t_final = s.simulation.t_final_s;
    const OutputSchedule schedule = OutputSchedule::of(s);
    for (std::size_t j = 0, n = schedule.size(); j < n; ++j) {
      const double t = schedule.time(j);
      if (!is_sampling_instant(t, T0, t_final))
        return EngineRefusal{"simulation.output_period",
                             "the output time t = " + std::to_string(t) +
                                 " s is not a sampling instant k*T0 (T0 = controller.period); the fleet engine "
                                 "knows the state at the sampling instants only"};
    }
  }
  return std::nullopt;
}

EngineChoice choose(const Scenario& s, Engine requested, bool outputs_at_samples) {
  if (requested == Engine::general) return {Engine::general, "--engine general: asked for"};
  std::optional<EngineRefusal> why = fleet_obstacle(s, outputs_at_samples);
  if (requested == Engine::fleet) {
    if (why) throw InputError({s.source, 0, why->key}, "--engine fleet: " + why->reason);
    return {Engine::fleet, "--engine fleet: asked for"};
  }
  const NetworkSpec& net = s.imperfections.network;
  if (!why && (net.has_delay() || net.has_loss()))
    why = EngineRefusal{net.has_delay() ? "network.delay" : "network.loss",
                        "the fleet engine counts the network's traffic in total only; the general simulator "
                        "counts it per node, as summary.json reports it"};
  if (why) return {Engine::general, why->key + ": " + why->reason};
  return {Engine::fleet, std::string(kFleetTakenWhy)};
}

/// Thrown by the fleet observer to stop a run as diverged.
struct Diverged {
  double t;
  std::string message;
};

/// The ideal network's traffic, node by node, as the general simulator counts it: at each of
/// `latches` samples every node sends one message per out-edge, all delivered and latched.
SimulationReport ideal_traffic(const Scenario& s, std::uint64_t latches) {
  const auto n = static_cast<std::size_t>(s.num_robots());
  SimulationReport r;
  r.nodes.resize(n + 1);
  for (std::size_t i = 0; i <= n; ++i) r.nodes[i].samples = latches;
  for (int i = 1; i <= static_cast<int>(n); ++i) {
    NodeTraffic& me = r.nodes[static_cast<std::size_t>(i)];
    me.broadcasts = latches;
    for (const InNeighbour& nb : s.graph.in_neighbours(i)) {
      me.latched += latches;
      NodeTraffic& from = r.nodes[static_cast<std::size_t>(nb.j)];
      from.sent += latches;
      from.delivered += latches;
    }
  }
  for (const NodeTraffic& t : r.nodes) {
    r.total.sent += t.sent, r.total.delivered += t.delivered, r.total.samples += t.samples;
    r.total.latched += t.latched, r.total.broadcasts += t.broadcasts;
  }
  return r;
}

RunStream run_general(const Scenario& s, const RunObserver& observer, const RunOptions& o, EngineChoice choice) {
  RunStream out{std::move(choice), {}, {}};
  SimulationOptions so;
  so.progress = o.progress;
  so.max_steps = o.max_steps;
  so.outputs_at_samples = o.outputs_at_samples;
  try {
    out.network = simulate(s, observer, so);
  } catch (const SimulationDiverged& e) {
    out.outcome = {true, e.time(), e.what()};
  }
  return out;
}

RunStream run_fleet(const Scenario& s, const RunObserver& observer, const RunOptions& o, EngineChoice choice) {
  RunStream out{std::move(choice), {}, {}};
  const double t_final = s.simulation.t_final_s;
  FleetEngineOptions fo;
  fo.threads = std::max(1, o.threads);
  // The scenario's fleet, imperfections and seed, on the shared leader track if one is given.
  FleetEngine engine = FleetEngine::from_scenario(s, fo, o.leader_track);

  // The schedule: every output time is a sampling instant (choose_engine checked it), so
  // walking both in order, sample k is reported when it is the next output time.
  const OutputSchedule schedule = OutputSchedule::of(s, o.outputs_at_samples);
  const std::size_t outputs = schedule.size();
  auto time_of = [&](std::size_t j) { return schedule.time(j); };
  const auto nodes = static_cast<std::size_t>(s.num_robots()) + 1;
  std::vector<Pose> world(nodes);
  std::vector<Velocity> inputs(nodes);
  std::size_t j = 0;
  try {
    engine.run([&](const FleetEngine& e, std::size_t k) {
      const double t = e.time();
      if (k > o.max_steps)
        throw Diverged{t, fmt::format("the step budget of {} steps ran out at t = {} s", o.max_steps, t)};
      const bool output = j < outputs && time_of(j) == t;
      const std::span<const Pose> shifted = e.shifted_poses();
      if (k == 0) {
        // At t = 0 the scenario's own world poses: the engine holds shifted poses, and
        // unshifting shift_by_offset(p) rounds (robot 1 of the paper at x = -0.33 came out
        // as -0.33000000000000007), where the general simulator reports p as given.
        world[0] = s.leader.initial_pose();
        for (std::size_t n = 1; n < nodes; ++n) world[n] = s.robots[n - 1].initial_pose;
      } else if (output) {
        // World poses, as FleetEngine::world_pose (unshift_by_offset, Remark 1), inline: a
        // sweep calls this at every sample of every run.
        world[0] = shifted[0];
        for (std::size_t n = 1; n < nodes; ++n) {
          const Offset& p = s.robots[n - 1].offset;
          world[n] = {shifted[n].x + p.px, shifted[n].y + p.py, shifted[n].theta};
        }
      }
      if (output) {
        // FleetEngine::input inline: the law's HoldPolicy at the sample itself (now = t_k).
        const LeaderBroadcast& b = e.leader().broadcast;
        const HoldPolicy hold = e.hold();
        inputs[0] = {b.v0, b.omega0};
        for (std::size_t n = 1; n < nodes; ++n) inputs[n] = hold.command(e.latched(static_cast<int>(n)), b, b);
        for (; j < outputs && time_of(j) == t; ++j)
          observer(Sample{t, world, shifted, inputs, inputs});  // no drive: as commanded
      }
      if (o.progress && (output || k % 1024 == 0)) o.progress(t / t_final);
    });
  } catch (const Diverged& d) {
    out.outcome = {true, d.t, d.message};
  }
  out.fleet_max_turn_rad = engine.max_turn_per_interval();
  if (out.outcome.diverged) return out;
  if (engine.diverged()) {
    // The engine stops at the first sample that breaks the divergence rule (sim/divergence.hpp).
    out.outcome = {true, engine.diverged_at(), engine.divergence_message()};
    return out;
  }
  const NetworkSpec& net = s.imperfections.network;
  if (net.has_delay() || net.has_loss()) {
    out.network.total = engine.traffic();  // the engine counts in total only
  } else {
    // The general simulator latches at t_final only when it reports an output there.
    std::uint64_t latches = engine.num_intervals() + 1;
    if (schedule.last() != t_final) --latches;
    out.network = ideal_traffic(s, latches);
  }
  return out;
}

}  // namespace

double last_output_time(const Scenario& scenario, bool outputs_at_samples) {
  return OutputSchedule::of(scenario, outputs_at_samples).last();
}

EngineChoice choose_engine(const Scenario& scenario, Engine requested) {
  return choose(scenario, requested, false);
}

RunStream stream_run(const Scenario& scenario, const RunObserver& observer, const RunOptions& options) {
  if (options.outputs_at_samples && scenario.controller.law == Law::continuous)
    throw std::invalid_argument("stream_run: the continuous law has no sampling instants to report at");
  EngineChoice choice = choose(scenario, options.engine, options.outputs_at_samples);
  if (choice.engine == Engine::fleet) return run_fleet(scenario, observer, options, std::move(choice));
  return run_general(scenario, observer, options, std::move(choice));
}

RunRecord simulate_run(const Scenario& scenario, const RunOptions& options) {
  RunRecord r;
  r.nodes = scenario.num_robots() + 1;
  const auto nodes = static_cast<std::size_t>(r.nodes);
  const std::size_t expected = OutputSchedule::of(scenario, options.outputs_at_samples).size();
  const std::size_t reserve = std::min<std::size_t>(expected, std::size_t{1} << 16);  // grows past that
  r.t.reserve(reserve);
  r.poses.reserve(reserve * nodes);
  r.inputs.reserve(reserve * nodes);
  r.commanded.reserve(reserve * nodes);
  RunStream s = stream_run(scenario, [&](const Sample& x) {
    r.t.push_back(x.t);
    r.poses.insert(r.poses.end(), x.poses.begin(), x.poses.end());
    r.inputs.insert(r.inputs.end(), x.inputs.begin(), x.inputs.end());
    r.commanded.insert(r.commanded.end(), x.commanded.begin(), x.commanded.end());
  }, options);
  r.engine = std::move(s.engine);
  r.outcome = std::move(s.outcome);
  r.network = std::move(s.network);
  r.fleet_max_turn_rad = s.fleet_max_turn_rad;
  return r;
}

}  // namespace cotrack
