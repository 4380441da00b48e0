// `cotrack compare`: one scenario under several laws (the paper's and its rivals), one table.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "commands.hpp"
#include "cotrack/analysis/quantile.hpp"
#include "cotrack/csv.hpp"
#include "cotrack/io/run_writer.hpp"
#include "cotrack/io/staged_directory.hpp"
#include "cotrack/study/compare.hpp"
#include "cotrack/study/sweep.hpp"
#include "plotting.hpp"
#include "terminal.hpp"

namespace cotrack::cli {
namespace {

struct CompareArgs {
  ScenarioArgs scenario;
  std::string laws = "sampled,continuous,kanayama,naive-hold";
  std::size_t runs = 1;
  std::uint64_t seed = 0;
  std::string initial;
  std::string out;
  bool plot = false;
};

std::string shown(double v, const char* unit = "") {
  if (std::isinf(v)) return "continuous";
  if (std::isnan(v)) return "never";
  return fmt::format("{:.3g}{}", v, unit);
}

int compare(const CompareArgs& args) {
  CompareSpec spec;
  spec.laws = parse_compare_laws(args.laws);
  spec.load = study_loader(args.scenario);
  spec.runs = args.runs;
  spec.seed = args.seed;
  if (!args.initial.empty()) spec.initial_radius = parse_initial_spec(args.initial);
  // Every law's scenario loads (and is refused, exit 2) before anything is simulated.
  std::string name;
  for (const std::string& law : spec.laws) name = compare_scenario(spec, law, 0).name;
  const std::filesystem::path folder =
      args.out.empty() ? std::filesystem::path("cotrack-out") / (name + "-compare") : std::filesystem::path(args.out);

  StagedDirectory staged(folder);
  // The scenario before each law's own overrides (compare.csv names the laws).
  write_scenario_yaml(staged.file("scenario.yaml"), args.scenario);
  TextFile table(staged.file("compare.csv"));
  TextFile curves(staged.file("curves.csv"));
  table.write("law,run,seed,final_error,settling_time_s,final_error_mod2pi,settling_time_mod2pi_s,peak_error,"
              "effort,excess_effort,messages_per_robot_s,leader_messages_per_robot_s,diverged\n");
  curves.write("law,run,t,error,error_mod2pi\n");
  const std::size_t total = spec.laws.size() * spec.runs;
  ProgressBar bar(fmt::format("comparing {} laws x {} runs", spec.laws.size(), spec.runs));
  std::vector<std::vector<CompareRun>> by_law(spec.laws.size());
  std::size_t done = 0;
  for (std::size_t l = 0; l < spec.laws.size(); ++l) {
    for (std::size_t r = 0; r < spec.runs; ++r, ++done) {
      CompareRun x = compare_one(spec, spec.laws[l], r, [&](double f) {
        bar.update((static_cast<double>(done) + f) / static_cast<double>(total));
      });
      table.write(csv_row(x.law, x.run, x.seed, x.final_error, x.settling_time_s, x.final_error_mod2pi,
                          x.settling_time_mod2pi_s, x.peak_error, x.effort, x.excess_effort, x.messages_per_robot_s,
                          x.leader_messages_per_robot_s, x.diverged));
      std::string rows;
      for (std::size_t j = 0; j < x.t.size(); ++j)
        append_csv_row(rows, x.law, x.run, x.t[j], x.error[j], x.error_mod2pi[j]);
      curves.write(rows);
      x.t.clear(), x.error.clear(), x.error_mod2pi.clear();
      by_law[l].push_back(std::move(x));
    }
  }
  bar.finish();
  table.close();
  curves.close();
  staged.commit();

  const bool many = spec.runs > 1;
  fmt::print("{} — {} law{}{}{}\n", name, spec.laws.size(), spec.laws.size() == 1 ? "" : "s",
             many ? fmt::format(", {} runs", spec.runs) : std::string(),
             spec.initial_radius ? fmt::format(", initial states random:{}", *spec.initial_radius) : std::string());
  if (many) fmt::print("  medians over the runs (settling: 'never' if the median run does not settle)\n");
  // One comparison for every law: E_2π, each heading error mod 2π (Kanayama's law tracks
  // headings mod 2π only); E on R, the paper's, is compare.csv's final_error, and a note below
  // says where the two differ.
  fmt::print("  errors with every heading error taken mod 2π, the same for every law (on R: compare.csv)\n");
  fmt::print("  {:<11} {:>10} {:>9} {:>9} {:>9} {:>9} {:>12} {:>8}\n", "law", "final err", "settling",
             "peak err", "effort", "excess", "msgs/robot/s", "diverged");
  for (std::size_t l = 0; l < spec.laws.size(); ++l) {
    auto col = [&](auto get) {
      std::vector<double> v;
      for (const CompareRun& x : by_law[l]) v.push_back(get(x));
      return quantile(v, 0.5);
    };
    std::size_t diverged = 0;
    for (const CompareRun& x : by_law[l]) diverged += x.diverged;
    fmt::print("  {:<11} {:>10} {:>9} {:>9} {:>9} {:>9} {:>12} {:>8}\n", spec.laws[l],
               fmt::format("{:.3e}", col([](const CompareRun& x) { return x.final_error_mod2pi; })),
               shown(col([](const CompareRun& x) { return x.settling_time_mod2pi_s.value_or(std::nan("")); }), " s"),
               fmt::format("{:.3g}", col([](const CompareRun& x) { return x.peak_error_mod2pi; })),
               shown(col([](const CompareRun& x) { return x.effort; })),
               shown(col([](const CompareRun& x) { return x.excess_effort; })),
               shown(col([](const CompareRun& x) { return x.messages_per_robot_s; })),
               fmt::format("{}/{}", diverged, by_law[l].size()));
  }
  for (const std::string& note : compare_notes(compare_scenario(spec, spec.laws[0], 0), spec.laws, by_law))
    fmt::print("  note: {}\n", note);
  fmt::print("  outputs in {} (compare.csv, curves.csv)\n", folder.string());
  std::size_t diverged = 0;
  for (const auto& runs : by_law)
    for (const CompareRun& x : runs) diverged += x.diverged;
  if (args.plot) render_module("cotrack.plot.compare", folder);
  return diverged ? 1 : 0;
}

}  // namespace

Action add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Run one scenario under several laws — the paper's sampled law (cont-000), its continuous\n"
      "law (cont-00), the naive hold, and Kanayama's tracking law (controller.law: kanayama,\n"
      "each robot given the leader's pose directly) — and write one table: final error,\n"
      "settling time, peak error, control effort and messages per robot per second.\n"
      "Each row is what `cotrack run --set controller.law=LAW` reports. See docs/compare.md.\n\n"
      "Examples:\n"
      "  cotrack compare --out out/compare                       # the paper's example, four laws\n"
      "  cotrack compare --laws sampled,kanayama --set controller.period=0.2 --out out/t02\n"
      "  cotrack compare --runs 20 --initial random:2 --seed 1 --out out/mc --plot");
  add_scenario_options(cmd, args->scenario, {.each = " for every law"});
  cmd->add_option("--laws", args->laws,
                  "Comma-separated laws to run, in this order: sampled, continuous, kanayama, naive-hold "
                  "(default all four). kanayama is sampled at controller.period when the scenario gives one")
      ->type_name("LIST");
  cmd->add_option("--runs", args->runs,
                  "Runs per law; run r draws its initial states as `cotrack sweep` does (default 1: the "
                  "scenario as it is)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "Seed of the draws; run r uses derive_seed(seed, r)");
  cmd->add_option("--initial", args->initial,
                  "random:R — initial positions uniform in a disc of radius R around the scenario's, "
                  "headings uniform in (-pi, pi]; the same states for every law")
      ->type_name("random:R");
  cmd->add_option("--out", args->out, "Output folder (default: cotrack-out/<scenario name>-compare)");
  cmd->add_flag("--plot", args->plot,
                "Draw compare.png/svg: the max formation error of each law over time (median and "
                "10-90% band with --runs)");
  cmd->footer(
      "Outputs (written to a temporary folder and renamed):\n"
      "  compare.csv  law,run,seed,final_error,settling_time_s,final_error_mod2pi,settling_time_mod2pi_s,\n"
      "               peak_error,effort,excess_effort,messages_per_robot_s,leader_messages_per_robot_s,\n"
      "               diverged (one row per law and run)\n"
      "  curves.csv   law,run,t,error,error_mod2pi: the max formation error E(t) at every output time, and\n"
      "               E with heading errors wrapped into [-pi, pi] (Kanayama's law tracks headings mod 2 pi)\n"
      "effort = mean over robots of the integral of v^2 + omega^2 (excess: of (v-v0)^2 + (omega-omega0)^2);\n"
      "messages: inf for a continuous law. Exit status: 0 ok, 1 a run diverged, 2 bad input.");
  return [args] { return compare(*args); };
}

}  // namespace cotrack::cli
