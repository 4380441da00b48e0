// `cotrack fleet`: one large run on the fleet engine — a summary and the robots asked for.

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <limits>
#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "budget.hpp"
#include "commands.hpp"
#include "cotrack/analysis/run_metrics.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/io/staged_directory.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/sim/generated_fleet.hpp"
#include "cotrack/study/sweep.hpp"
#include "terminal.hpp"

namespace cotrack::cli {
namespace {

struct FleetArgs {
  ScenarioArgs scenario;
  std::int64_t robots = 0;  // 0: the scenario's own robots
  bool force = false;
  std::string graph;
  std::string initial;
  std::uint64_t seed = 1;
  int threads = 0;
  std::string record;
  std::string out;
};

/// "0,1,2" → {0, 1, 2}, each in 0..n (0 is the leader).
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

/// What the run will allocate, write and compute, said and checked before anything is made.
void check_fleet_cost(const Scenario& s, const FleetArgs& args, const std::optional<GraphFamily>& family) {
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
  const std::string source = args.scenario.path.empty() ? "<embedded paper scenario>" : args.scenario.path;
  const SourceLocation memory_at = args.robots > 0 ? SourceLocation{"--robots", 0, "--robots"}
                                                   : SourceLocation{source, 0, "robots"};
  refuse_bytes_above(bytes, Limits::max_memory_bytes(),
               fmt::format("cotrack fleet would allocate about {} for {} robots and {} edges (the limit is half "
                           "this machine's memory, {})",
                           human_bytes(bytes), human_count(n), human_count(edges),
                           human_bytes(Limits::max_memory_bytes())),
               memory_at.file, memory_at.key, "use fewer robots or a sparser --graph", args.force);
  if (args.robots > std::numeric_limits<int>::max())
    throw InputError({"--robots", 0, "--robots"},
                     fmt::format("{} robots: the fleet engine numbers robots with 32-bit ints, so at most {}",
                                 args.robots, std::numeric_limits<int>::max()));
  refuse_above(n * intervals, Limits::max_fleet_robot_intervals,
               fmt::format("cotrack fleet would simulate {} robot-intervals ({} robots x {} intervals; at about "
                           "10 ns each, {:.2g} s of one core)",
                           human_count(n * intervals), human_count(n), human_count(intervals), n * intervals * 1e-8),
               source, "controller.period", "raise controller.period, lower simulation.t_final or use fewer robots",
               args.force);
  std::size_t recorded = 0;
  for (char c : args.record) recorded += c == ',';
  if (!args.record.empty()) ++recorded;
  const double record_bytes = (intervals + 1) * static_cast<double>(recorded) * 80;
  refuse_bytes_above(record_bytes, Limits::max_output_bytes,
               fmt::format("cotrack fleet would write {} rows (about {}) to record.csv",
                           human_count((intervals + 1) * static_cast<double>(recorded)), human_bytes(record_bytes)),
               "--record", "--record", "record fewer robots or raise controller.period", args.force);
  check_leader_turn(s, args.force);
  if (n > 1e6 || bytes > 1e9)
    fmt::print(stderr, "cotrack: fleet: {} robots, about {} edges, {} intervals: about {} of memory\n",
               human_count(n), human_count(edges), human_count(intervals), human_bytes(bytes));
}

int fleet(const FleetArgs& args) {
  Scenario s = load_scenario(args.scenario);
  const std::string source = args.scenario.path.empty() ? "<embedded paper scenario>" : args.scenario.path;
  if (s.controller.law == Law::continuous)
    throw InputError({source, 0, "controller.law"},
                     "cotrack fleet runs the sampled-data laws (sampled, naive-hold); "
                     "run the continuous law with `cotrack run`, or add --set controller.law=sampled");
  if (const auto refusal = fleet_engine_refusal(s))
    throw InputError({source, 0, refusal->key}, refusal->reason);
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

  // The robots: made up around the leader (--robots N), or the scenario's own.
  std::vector<Pose> shifted;
  std::vector<Offset> offsets;
  InAdjacency graph;
  const std::optional<GraphFamily> family =
      args.graph.empty() ? std::nullopt : std::optional(parse_graph_family(args.graph, {"--graph", 0, "--graph"}));
  const bool perturb = !args.initial.empty();
  const double radius = perturb ? parse_initial_spec(args.initial) : 2.0;
  check_fleet_cost(s, args, family);
  if (args.robots > 0) {
    GeneratedFleet f = generate_fleet(s.leader.initial_pose(), static_cast<int>(args.robots), radius,
                                      family.value_or(parse_graph_family("random:3", {"--graph", 0, "--graph"})),
                                      args.seed);
    shifted = std::move(f.initial);
    graph = std::move(f.graph);
  } else {
    SplitMix64 rng(derive_seed(args.seed, 2));
    for (const RobotSpec& r : s.robots) {
      const Pose p = perturb ? random_pose_around(r.initial_pose, radius, rng) : r.initial_pose;
      shifted.push_back(shift_by_offset(p, r.offset));
      offsets.push_back(r.offset);
    }
    graph = family ? make_graph(*family, s.num_robots(), args.seed) : InAdjacency::from_digraph(s.graph);
  }
  const int n = graph.num_robots;
  if (!graph.has_spanning_tree_from_leader())
    throw InputError({args.graph.empty() ? source : "--graph", 0, args.graph.empty() ? "graph" : "--graph"},
                     "the leader (node 0) does not reach every robot: the fleet cannot track it");
  const std::vector<int> record = parse_record(args.record, n);
  const std::size_t edges = graph.num_edges();

  StagedDirectory out(args.out);
  std::optional<TextFile> record_file;
  if (!record.empty()) {
    record_file.emplace(out.file("record.csv"));
    record_file->write("t,robot,x,y,theta\n");
  }
  const int threads = args.threads > 0 ? args.threads
                                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const auto t0 = std::chrono::steady_clock::now();
  FleetEngineOptions options;
  options.threads = threads;
  options.imperfections = s.imperfections;  // network delay and loss, sensing noise
  options.seed = s.seed;
  FleetEngine engine(s.leader, s.controller.period_s, s.simulation.t_final_s, s.controller.law, s.controller.gains,
                     std::move(graph), std::move(shifted), std::move(offsets), options);
  RunMetrics metrics;
  ProgressBar bar("fleet");
  const std::size_t K = engine.num_intervals();
  std::string buffer;
  InterruptScope interrupt;  // Ctrl-C: the engine stops at the next sample, the staging folder goes
  engine.run([&](const FleetEngine& e, std::size_t k) {
    InterruptScope::throw_if_interrupted();
    metrics.add(e.time(), e.shifted_poses());
    for (int i : record) {
      const Pose p = e.world_pose(i);
      buffer += fmt::format("{},{},{},{},{}\n", e.time(), i, p.x, p.y, p.theta);
    }
    if (record_file && buffer.size() > (1 << 16)) record_file->write(buffer), buffer.clear();
    if (k % 16 == 0) bar.update(static_cast<double>(k) / static_cast<double>(K));
  });
  bar.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (record_file) {
    record_file->write(buffer);
    record_file->close();
  }
  const RunSummary sum = metrics.summary();
  // The common schema, then what only the fleet engine reports.
  const std::string reason =
      engine.diverged() ? fmt::format("a pose stopped being finite after the sample at t = {} s", engine.diverged_at())
                        : std::string();
  nlohmann::ordered_json j = summary_json(
      s, sum, {.engine = "fleet", .num_robots = n, .diverged = engine.diverged(), .diverged_reason = reason});
  j["edges"] = edges;
  j["intervals"] = K;
  j["threads"] = threads;
  j["seed"] = args.seed;
  j["wall_s"] = wall;
  j["ns_per_robot_interval"] = wall * 1e9 / static_cast<double>(n) / static_cast<double>(K);
  j["engine_bytes"] = engine.memory_bytes();
  if (engine.diverged()) j["diverged_at"] = engine.diverged_at();
  j["max_turn_per_interval"] = engine.max_turn_per_interval();
  if (!s.imperfections.ideal()) {  // the network's traffic, in total (as cotrack run's)
    const NodeTraffic tr = engine.traffic();
    j["network"] = {{"sent", tr.sent},         {"delivered", tr.delivered}, {"lost", tr.lost},
                    {"samples", tr.samples},   {"latched", tr.latched},     {"mean_age", tr.mean_age_s},
                    {"max_age", tr.max_age_s}, {"seed", s.seed}};
  }
  j["recorded"] = record;
  write_json(out.file("summary.json"), j);
  out.commit();
  fmt::print("{} robots, {} edges, {} intervals in {:.3g} s ({:.1f} ns per robot and interval); "
             "final max error {:.3g}{} -> {}\n",
             n, edges, K, wall, j["ns_per_robot_interval"].get<double>(), sum.final_max_error,
             engine.diverged() ? " (diverged)" : "", args.out);
  if (engine.max_turn_per_interval() > 0.5)
    fmt::print(stderr,
               "cotrack: note: a robot turned by {:.2g} rad against the leader within one sampling interval; "
               "above about 0.5 rad the engine's quadrature is no longer at rounding level (about 1e-9 at "
               "1.5 rad). A shorter controller.period, or `cotrack run`, is exact.\n",
               engine.max_turn_per_interval());
  return engine.diverged() ? 1 : 0;
}

}  // namespace

Action add_fleet_command(CLI::App& app) {
  auto args = std::make_shared<FleetArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fleet",
      "One large run of the sampled-data law on the fleet engine (any number of robots,\n"
      "threads over robots, the same bits for any thread count). Writes OUT/summary.json\n"
      "(timing, final and peak formation error, settling time, decay rate) and, for the\n"
      "robots named by --record, OUT/record.csv (t,robot,x,y,theta at every sample).\n"
      "Never every robot: a million robots over 1000 samples would be 72 GB of CSV.\n\n"
      "Examples:\n"
      "  cotrack fleet --robots 100000 --record 0,1,2 --out big\n"
      "  cotrack fleet --robots 1000000 --graph random:3 --set simulation.t_final=40 --out huge\n"
      "  cotrack fleet my.yaml --initial random:1 --record 1 --out mine   (the scenario's robots)");
  cmd->add_option("SCENARIO", args->scenario.path,
                  "Scenario file (YAML) for the leader, gains, period and duration; default: the paper's");
  cmd->add_option("--robots", args->robots,
                  "Make up N robots around the leader (zero offsets, random:3 graph unless --graph); "
                  "default: the scenario's robots")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--graph", args->graph,
                  "Graph family: chain, cycle, star, complete, random:K (spanning tree from the leader "
                  "guaranteed, seeded) or file:PATH")
      ->type_name("FAMILY[:ARGS]");
  cmd->add_option("--initial", args->initial,
                  "random:R — positions uniform in a disc of radius R (default 2 with --robots), "
                  "headings uniform in (-pi, pi]")
      ->type_name("random:R");
  cmd->add_option("--seed", args->seed, "Seed of the graph and the initial states (default 1)");
  cmd->add_option("--threads", args->threads, "Threads over robots (default: all cores; 2048 robots at least each)");
  cmd->add_option("--record", args->record, "Robots to record, e.g. 0,1,2 (0 is the leader)")->type_name("LIST");
  cmd->add_option("--set", args->scenario.sets, "Override a scenario key (repeatable)")->type_name("KEY=VALUE");
  cmd->add_option("--out", args->out, "Output folder (written whole or not at all)")->required();
  cmd->add_flag("--force", args->force, "Run even above the limits on memory, work and output (docs/reliability.md)");
  return [args] { return fleet(*args); };
}

}  // namespace cotrack::cli
