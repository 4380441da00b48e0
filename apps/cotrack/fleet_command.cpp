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
#include "cotrack/csv.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/io/staged_directory.hpp"
#include "cotrack/random/splitmix.hpp"
#include "cotrack/sim/fleet_engine.hpp"
#include "cotrack/sim/generated_fleet.hpp"
#include "cotrack/study/sweep.hpp"
#include "cotrack/use/fleet_run.hpp"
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

int fleet(const FleetArgs& args) {
  Scenario s = load_scenario(args.scenario);
  FleetRequest request{.robots = args.robots, .graph = args.graph, .initial = args.initial, .seed = args.seed,
                       .threads = args.threads > 0 ? args.threads
                                                   : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
                       .record = args.record, .force = args.force};
  // Every check and the cost before anything is made (cotrack/use/fleet_run.hpp).
  FleetPlan plan = plan_fleet(s, request);
  if (!plan.note.empty()) fmt::print(stderr, "cotrack: {}\n", plan.note);
  const std::vector<int> record = plan.record;
  const int n = plan.robots;
  const std::size_t edges = plan.edges;

  StagedDirectory out(args.out);
  // The scenario as loaded; with --robots the fleet is made up (summary.json: seed, edges).
  write_scenario_yaml(out.file("scenario.yaml"), args.scenario);
  std::optional<TextFile> record_file;
  if (!record.empty()) {
    record_file.emplace(out.file("record.csv"));
    record_file->write("t,robot,x,y,theta\n");
  }
  ProgressBar bar("fleet");
  std::string buffer;
  InterruptScope interrupt;  // Ctrl-C: the engine stops at the next sample, the staging folder goes
  const FleetResult result = run_fleet(
      std::move(plan),
      [&](const FleetEngine& e, std::size_t) {
        InterruptScope::throw_if_interrupted();
        for (int i : record) {
          const Pose p = e.world_pose(i);
          append_csv_row(buffer, e.time(), i, p.x, p.y, p.theta);
        }
        if (record_file && buffer.size() > (1 << 16)) record_file->write(buffer), buffer.clear();
      },
      [&](double f) { bar.update(f); });
  bar.finish();
  if (record_file) {
    record_file->write(buffer);
    record_file->close();
  }
  const nlohmann::ordered_json& j = result.summary;
  write_json(out.file("summary.json"), j);
  out.commit();
  fmt::print("{} robots, {} edges, {} intervals in {:.3g} s ({:.1f} ns per robot and interval); "
             "final max error {:.3g}{} -> {}\n",
             n, edges, j["intervals"].get<std::size_t>(), j["wall_s"].get<double>(),
             j["ns_per_robot_interval"].get<double>(), j["final_max_error"].get<double>(),
             result.diverged ? " (diverged)" : "", args.out);
  if (result.diverged)
    fmt::print("  DIVERGED at t = {} s: {}\n", j["diverged_at_s"].get<double>(), j["diverged_reason"].get<std::string>());
  if (!result.note.empty()) fmt::print(stderr, "cotrack: note: {}\n", result.note);
  return result.diverged ? 1 : 0;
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
  add_scenario_options(cmd, args->scenario, {.reads = " for the leader, gains, period and duration"});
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
  cmd->add_option("--out", args->out, "Output folder (written whole or not at all)")->required();
  cmd->add_flag("--force", args->force, "Run even above the limits on memory, work and output (docs/reliability.md)");
  return [args] { return fleet(*args); };
}

}  // namespace cotrack::cli
