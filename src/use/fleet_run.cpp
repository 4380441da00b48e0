#include "cotrack/use/fleet_run.hpp"

#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>

#include "cotrack/analysis/convergence.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/error.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/generated_fleet.hpp"
#include "cotrack/study/sweep.hpp"
#include "cotrack/use/requests.hpp"

namespace cotrack {

std::vector<int> parse_record(const std::string& text, int n) {
  const SourceLocation at{"--record", 0, "--record"};
  std::vector<int> ids;
  std::size_t pos = 0;
  while (pos <= text.size() && !text.empty()) {
    const std::size_t comma = std::min(text.find(',', pos), text.size());
    int id = -1;
    const char* b = text.data() + pos;
    const char* e = text.data() + comma;
    const auto [p, ec] = std::from_chars(b, e, id);
    if (ec != std::errc() || p != e)
      throw InputError(at, "expected robot numbers separated by commas, e.g. 0,1,2; got \"" + text + "\"");
    if (id < 0 || id > n)
      throw InputError(at, fmt::format("robot {} does not exist: the fleet has robots 1..{} and the leader 0", id, n));
    ids.push_back(id);
    pos = comma + 1;
  }
  return ids;
}

namespace {

/// What the run will allocate, write and compute, said and checked before anything is made;
/// returns the note for a very large fleet (empty otherwise).
std::string check_fleet_cost(const Scenario& s, const FleetRequest& args, const std::optional<GraphFamily>& family) {
  const double n = args.robots > 0 ? static_cast<double>(args.robots) : s.num_robots();
  // In-edges per robot: the family's (complete: all others), or the scenario's own graph.
  const GraphKind kind = family ? family->kind : args.robots > 0 ? GraphKind::random : GraphKind::file;
  const double per_robot_edges = kind == GraphKind::complete ? n
                                 : kind == GraphKind::random ? (family ? family->indegree : 3)
                                 : kind == GraphKind::file && !family
                                     ? static_cast<double>(s.graph.edges().size()) / std::max(1.0, n)
                                     : 2.0;  // chain, cycle, star, and a file (not read yet): about 1-2
  const double edges = n * per_robot_edges;
  // The engine's arrays (FleetEngine::memory_bytes: pose, e^{iθ}, broadcast, feedback, offset,
  // CSR row start per robot; source and weight per edge), the generated fleet's copy of the
  // initial poses and graph, and the metrics' per-robot scratch.
  const double bytes = n * (2 * sizeof(Pose) + sizeof(UnitComplex) + sizeof(RobotBroadcast) +
                            sizeof(ConsensusFeedback) + sizeof(Offset) + sizeof(std::uint32_t) + 3 * sizeof(double)) +
                       2 * edges * (sizeof(std::int32_t) + sizeof(double));
  const double intervals = std::ceil(s.simulation.t_final_s / s.controller.period_s);
  const std::string& source = s.source;
  const SourceLocation memory_at = args.robots > 0 ? SourceLocation{"--robots", 0, "--robots"}
                                                   : SourceLocation{source, 0, "robots"};
  refuse_bytes_above(bytes, RequestLimits::max_memory_bytes(),
                     fmt::format("cotrack fleet would allocate about {} for {} robots and {} edges (the limit is half "
                                 "this machine's memory, {})",
                                 human_bytes(bytes), human_count(n), human_count(edges),
                                 human_bytes(RequestLimits::max_memory_bytes())),
                     memory_at.file, memory_at.key, "use fewer robots or a sparser --graph", args.force);
  if (args.robots > std::numeric_limits<int>::max())
    throw InputError({"--robots", 0, "--robots"},
                     fmt::format("{} robots: the fleet engine numbers robots with 32-bit ints, so at most {}",
                                 args.robots, std::numeric_limits<int>::max()));
  refuse_above(n * intervals, RequestLimits::max_fleet_robot_intervals,
               fmt::format("cotrack fleet would simulate {} robot-intervals ({} robots x {} intervals; at about "
                           "10 ns each, {:.2g} s of one core)",
                           human_count(n * intervals), human_count(n), human_count(intervals), n * intervals * 1e-8),
               source, "controller.period", "raise controller.period, lower simulation.t_final or use fewer robots",
               args.force);
  std::size_t recorded = 0;
  for (char c : args.record) recorded += c == ',';
  if (!args.record.empty()) ++recorded;
  const double record_bytes = (intervals + 1) * static_cast<double>(recorded) * 80;
  refuse_bytes_above(record_bytes, RequestLimits::max_output_bytes,
                     fmt::format("cotrack fleet would write {} rows (about {}) to record.csv",
                                 human_count((intervals + 1) * static_cast<double>(recorded)),
                                 human_bytes(record_bytes)),
                     "--record", "--record", "record fewer robots or raise controller.period", args.force);
  check_leader_turn(s, args.force);
  if (n > 1e6 || bytes > 1e9)
    return fmt::format("fleet: {} robots, about {} edges, {} intervals: about {} of memory", human_count(n),
                       human_count(edges), human_count(intervals), human_bytes(bytes));
  return {};
}

}  // namespace

FleetPlan plan_fleet(const Scenario& s, const FleetRequest& args) {
  const std::string& source = s.source;
  if (s.controller.law == Law::continuous)
    throw InputError({source, 0, "controller.law"},
                     "cotrack fleet runs the sampled-data laws (sampled, naive-hold); "
                     "run the continuous law with `cotrack run`, or add --set controller.law=sampled");
  if (const auto refusal = fleet_engine_refusal(s)) throw InputError({source, 0, refusal->key}, refusal->reason);
  // Reports of `cotrack run` the fleet command does not make (it writes no per-robot
  // trajectories): refused, never silently left out.
  if (s.bodies.safety_radius_m)
    throw InputError({source, 0, "safety"},
                     "cotrack fleet does not report close approaches (it keeps no per-robot trajectory); "
                     "`cotrack run` does, or remove safety");
  if (s.bodies.arena)
    throw InputError({source, 0, "arena"},
                     "cotrack fleet does not report the time outside the arena (it keeps no per-robot "
                     "trajectory); `cotrack run` does, or remove arena");

  FleetPlan plan;
  plan.scenario = &s;
  plan.request = args;
  // The robots: made up around the leader (--robots N), or the scenario's own.
  const std::optional<GraphFamily> family =
      args.graph.empty() ? std::nullopt : std::optional(parse_graph_family(args.graph, {"--graph", 0, "--graph"}));
  const bool perturb = !args.initial.empty();
  const double radius = perturb ? parse_initial_spec(args.initial) : 2.0;
  plan.note = check_fleet_cost(s, args, family);
  if (args.robots > 0) {
    GeneratedFleet f = generate_fleet(s.leader.initial_pose(), static_cast<int>(args.robots), radius,
                                      family.value_or(parse_graph_family("random:3", {"--graph", 0, "--graph"})),
                                      args.seed);
    plan.shifted = std::move(f.initial);
    plan.graph = std::move(f.graph);
  } else {
    SplitMix64 rng(derive_seed(args.seed, 2));
    for (const RobotSpec& r : s.robots) {
      const Pose p = perturb ? random_pose_around(r.initial_pose, radius, rng) : r.initial_pose;
      plan.shifted.push_back(shift_by_offset(p, r.offset));
      plan.offsets.push_back(r.offset);
    }
    plan.graph = family ? make_graph(*family, s.num_robots(), args.seed) : InAdjacency::from_digraph(s.graph);
  }
  plan.robots = plan.graph.num_robots;
  if (!plan.graph.has_spanning_tree_from_leader())
    throw InputError({args.graph.empty() ? source : "--graph", 0, args.graph.empty() ? "graph" : "--graph"},
                     "the leader (node 0) does not reach every robot: the fleet cannot track it");
  plan.record = parse_record(args.record, plan.robots);
  plan.edges = plan.graph.num_edges();
  return plan;
}

FleetResult run_fleet(FleetPlan&& plan, const FleetEngine::Observer& observer,
                      const std::function<void(double)>& progress) {
  const Scenario& s = *plan.scenario;
  const int n = plan.robots;
  const int threads = std::max(plan.request.threads, 1);
  const auto t0 = std::chrono::steady_clock::now();
  FleetEngineOptions options;
  options.threads = threads;
  options.imperfections = s.imperfections;  // network delay and loss, sensing noise
  options.seed = s.seed;
  options.divergence_bound = s.simulation.divergence_bound;  // the one rule (sim/divergence.hpp)
  const double threshold = convergence_threshold(s.analysis.threshold, plan.offsets);
  FleetEngine engine(s.leader, s.controller.period_s, s.simulation.t_final_s, s.controller.law, s.controller.gains,
                     std::move(plan.graph), std::move(plan.shifted), std::move(plan.offsets), options);
  // The engine reports every sample k = 0..K, the last at t_K = t_final exactly
  // (sim/sampling_grid.hpp): the metrics stream, holding nothing per sample.
  RunMetrics metrics(RunMetricsOptions{.settle_threshold = threshold, .horizon_s = s.simulation.t_final_s});
  const std::size_t K = engine.num_intervals();
  engine.run([&](const FleetEngine& e, std::size_t k) {
    metrics.add(e.time(), e.shifted_poses());
    if (observer) observer(e, k);
    if (progress && k % 16 == 0) progress(static_cast<double>(k) / static_cast<double>(K));
  });
  if (progress) progress(1.0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const RunSummary sum = metrics.summary();
  // The common schema, then what only the fleet engine reports.
  FleetResult out;
  out.diverged = engine.diverged();
  nlohmann::ordered_json& j = out.summary;
  j = summary_json(s, sum,
                   {.engine = "fleet", .num_robots = n, .diverged = engine.diverged(),
                    .diverged_at_s = engine.diverged_at(),
                    .diverged_reason = engine.diverged() ? engine.divergence_message() : std::string()});
  j["edges"] = plan.edges;
  j["intervals"] = K;
  j["threads"] = threads;
  j["seed"] = plan.request.seed;
  j["wall_s"] = wall;
  j["ns_per_robot_interval"] = wall * 1e9 / static_cast<double>(n) / static_cast<double>(K);
  j["engine_bytes"] = engine.memory_bytes();
  j["max_turn_per_interval"] = engine.max_turn_per_interval();
  if (!s.imperfections.ideal()) {  // the network's traffic, in total (as cotrack run's)
    const NodeTraffic tr = engine.traffic();
    j["network"] = {{"sent", tr.sent},         {"delivered", tr.delivered}, {"lost", tr.lost},
                    {"samples", tr.samples},   {"latched", tr.latched},     {"mean_age", tr.mean_age_s},
                    {"max_age", tr.max_age_s}, {"seed", s.seed}};
  }
  j["recorded"] = plan.record;
  if (engine.max_turn_per_interval() > 0.5)
    out.note = fmt::format(
        "a robot turned by {:.2g} rad against the leader within one sampling interval; above about 0.5 rad the "
        "engine's quadrature is no longer at rounding level (about 1e-9 at 1.5 rad). A shorter controller.period, "
        "or `cotrack run`, is exact.",
        engine.max_turn_per_interval());
  return out;
}

}  // namespace cotrack
