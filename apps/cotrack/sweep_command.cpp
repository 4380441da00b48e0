// `cotrack sweep`: many runs of one scenario, one CSV row per run.

#include <fmt/format.h>

#include <cmath>
#include <thread>

#include "budget.hpp"
#include "commands.hpp"
#include "cotrack/study/sweep.hpp"
#include "terminal.hpp"

namespace cotrack::cli {
namespace {

struct SweepArgs {
  ScenarioArgs scenario;
  std::size_t runs = 1;
  std::uint64_t seed = 0;
  std::string out;
  std::string initial;
  std::string graph;
  std::vector<std::string> params;
  int threads = 0;
  std::string shard;
  bool resume = false;
  bool force = false;
};

int sweep(const SweepArgs& args) {
  SweepSpec spec;
  spec.load = study_loader(args.scenario);
  spec.runs = args.runs;
  spec.seed = args.seed;
  if (!args.initial.empty()) spec.initial_radius = parse_initial_spec(args.initial);
  if (!args.graph.empty()) spec.graph = parse_graph_family(args.graph, {"--graph", 0, "--graph"});
  for (const std::string& p : args.params) spec.params.push_back(parse_sweep_param(p));
  spec.threads = args.threads > 0 ? args.threads
                                  : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!args.shard.empty()) std::tie(spec.shard, spec.shards) = parse_shard(args.shard);

  // Reports of `cotrack run` that the sweep's columns do not carry: said, not silently dropped.
  // (A drive changes the runs themselves, and the sweep simulates it.)
  if (const Scenario s = spec.load({}); s.bodies.any())
    fmt::print(stderr, "cotrack: note: {} reported by `cotrack run` only; the sweep's rows do not carry it\n",
               s.bodies.safety_radius_m && s.bodies.arena ? "safety and arena are"
               : s.bodies.safety_radius_m                  ? "safety is"
                                                          : "arena is");
  // The size of the study before any grid point is built: runs x grid points, this shard's.
  double total = static_cast<double>(spec.runs);
  for (const SweepParam& p : spec.params) total *= p.count;
  const double mine = std::ceil(total / spec.shards);
  const double bytes = mine * (60.0 + 20.0 * static_cast<double>(spec.params.size()));
  refuse_above(mine, Limits::max_sweep_runs,
               fmt::format("cotrack sweep would do {} runs{} in this process, each a whole simulation, and "
                           "write about {}", human_count(mine), spec.shards > 1 ? " (its shard)" : "",
                           human_bytes(bytes)),
               "--runs", "--runs", "lower --runs or a --param's N, or split it with --shard I/M", args.force);
  refuse_bytes_above(bytes, Limits::max_output_bytes, fmt::format("cotrack sweep would write about {}", human_bytes(bytes)),
               args.out, "--out", "lower --runs", args.force);
  if (mine > 1e5)
    fmt::print(stderr, "cotrack: sweep: {} runs in this process, about {} of CSV\n", human_count(mine),
               human_bytes(bytes));
  const Sweep study(std::move(spec));
  ProgressBar bar("sweep");
  const SweepReport rep = study.run(args.out, args.resume, [&](std::size_t done, std::size_t total) {
    bar.update(total ? static_cast<double>(done) / static_cast<double>(total) : 1.0);
  });
  bar.finish();
  fmt::print("{} runs of {} in {} ({} already there, {} written)\n", rep.shard_runs, rep.total_runs,
             args.out, rep.already_done, rep.written);
  return 0;
}

}  // namespace

Action add_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sweep",
      "Run a scenario many times, varying initial states, graphs and scenario keys, and write\n"
      "one CSV row per run (run,seed,<params>,final_error,settling_time,decay_rate,diverged).\n"
      "Rows come in run order whatever --threads; --resume continues an interrupted file.\n\n"
      "Examples:\n"
      "  cotrack sweep --runs 10000 --seed 1 --initial random:2 --out mc.csv\n"
      "  cotrack sweep --runs 20 --param controller.period=0.01:0.5:25:log --out period.csv\n"
      "  cotrack sweep my.yaml --runs 100 --graph random:3 --shard 3/8 --out part3.csv");
  cmd->add_option("SCENARIO", args->scenario.path, "Scenario file (YAML); default: the paper's example");
  cmd->add_option("--runs", args->runs, "Runs per parameter point (default 1)")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "Seed of the study; run r uses a seed derived from (seed, r)");
  cmd->add_option("--out", args->out, "Output CSV file")->required();
  cmd->add_option("--initial", args->initial,
                  "random:R — initial positions uniform in a disc of radius R around the scenario's, "
                  "headings uniform in (-pi, pi]")
      ->type_name("random:R");
  cmd->add_option("--graph", args->graph,
                  "Graph family: chain, cycle, star, complete, random:K (in-degree K, spanning tree "
                  "from the leader guaranteed, seeded per run) or file:PATH (lines \"from to [weight]\")")
      ->type_name("FAMILY[:ARGS]");
  cmd->add_option("--param", args->params,
                  "Vary a scenario key over A..B in N steps, linear or (':log') geometric; repeatable, "
                  "the grid is the product")
      ->type_name("KEY=A:B:N[:log]");
  cmd->add_option("--set", args->scenario.sets, "Override a scenario key for every run (repeatable)")
      ->type_name("KEY=VALUE");
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)");
  cmd->add_option("--shard", args->shard, "Run only runs r with r mod M = I (cluster job arrays)")
      ->type_name("I/M");
  cmd->add_flag("--resume", args->resume, "Keep the complete rows of --out and continue after them");
  cmd->add_flag("--force", args->force, "Run even above the limit on the number of runs (docs/reliability.md)");
  return [args] { return sweep(*args); };
}

}  // namespace cotrack::cli
