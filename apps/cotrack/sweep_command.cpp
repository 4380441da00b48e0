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

  // What the study refuses and costs, before any grid point is built (cotrack/use/requests.hpp).
  const SweepCost cost = check_sweep_request(spec, args.out, args.force);
  if (!cost.note.empty()) fmt::print(stderr, "cotrack: note: {}\n", cost.note);
  const double mine = cost.runs, bytes = cost.bytes;
  if (mine > 1e5)
    fmt::print(stderr, "cotrack: sweep: {} runs in this process, about {} of CSV\n", human_count(mine),
               human_bytes(bytes));
  const Sweep study(std::move(spec));
  ProgressBar bar("sweep");
  // Ctrl-C stops the study after the row being written: every row on disk is complete
  // (each is flushed as it goes), so the file is a prefix that --resume continues.
  InterruptScope interrupt;
  std::size_t rows = 0, of = 0;
  SweepReport rep;
  try {
    rep = study.run(args.out, args.resume, [&](std::size_t done, std::size_t total) {
      rows = done, of = total;
      bar.update(total ? static_cast<double>(done) / static_cast<double>(total) : 1.0);
      InterruptScope::throw_if_interrupted();
    });
  } catch (const Interrupted&) {
    bar.finish();
    fmt::print(stderr,
               "cotrack: sweep interrupted (Ctrl-C) after {} of {} runs; {} keeps them, and the same command "
               "with --resume continues\n",
               rows, of, args.out);
    return 130;
  }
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
      "one CSV row per run (run,seed,<params>,final_error,settling_time,decay_rate,diverged,threshold:\n"
      "the settling threshold of analysis.threshold; diverged by the rule of docs/outputs.md).\n"
      "Rows come in run order whatever --threads; --resume continues an interrupted file.\n\n"
      "Examples:\n"
      "  cotrack sweep --runs 10000 --seed 1 --initial random:2 --out mc.csv\n"
      "  cotrack sweep --runs 20 --param controller.period=0.01:0.5:25:log --out period.csv\n"
      "  cotrack sweep my.yaml --runs 100 --graph random:3 --shard 3/8 --out part3.csv");
  add_scenario_options(cmd, args->scenario, {.each = " for every run"});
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
  cmd->add_option("--threads", args->threads, "Worker threads (default: all cores)");
  cmd->add_option("--shard", args->shard, "Run only runs r with r mod M = I (cluster job arrays)")
      ->type_name("I/M");
  cmd->add_flag("--resume", args->resume, "Keep the complete rows of --out and continue after them");
  cmd->add_flag("--force", args->force, "Run even above the limit on the number of runs (docs/reliability.md)");
  return [args] { return sweep(*args); };
}

}  // namespace cotrack::cli
