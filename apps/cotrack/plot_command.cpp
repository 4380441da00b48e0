// `cotrack plot DIR... [--overlay] [--label NAME]...`: the figures of run folders already
// written, by the Python package (python/cotrack/plot) as `run --plot` draws them — each
// folder's figures, or with --overlay E(t) of every run on one figure, one --label per DIR.

#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "cotrack/error.hpp"
#include "plotting.hpp"

namespace cotrack::cli {
namespace {

struct PlotArgs {
  std::vector<std::string> dirs;
  std::vector<std::string> labels;
  bool overlay = false;
  std::string out = "overlay";
  std::string formats;
  bool no_gif = false;
};

/// Bad arguments are InputErrors (exit 2), checked before Python starts, so the message is
/// one line naming the argument.
void check(const PlotArgs& args) {
  for (const std::string& dir : args.dirs) {
    if (!std::filesystem::is_directory(dir))
      throw InputError({dir, 0, ""}, "run folder not found (expected the --out folder of `cotrack run`)");
    if (!std::filesystem::exists(std::filesystem::path(dir) / "trajectory.csv"))
      throw InputError({dir, 0, ""}, "not a run folder: it has no trajectory.csv");
  }
  if (!args.labels.empty() && !args.overlay)
    throw InputError({"--label", 0, ""}, "names a run in the overlay figure: use it with --overlay");
  if (!args.labels.empty() && args.labels.size() != args.dirs.size())
    throw InputError({"--label", 0, ""},
                     fmt::format("{} --label for {} folders: give one --label per DIR, in order", args.labels.size(),
                                 args.dirs.size()));
}

int plot(const PlotArgs& args) {
  check(args);
  // Python's exit status: 0 done, 2 a bad input file (its message names it), 3 packages
  // missing (its message names them), 1 other; cotrack's are 0, 2 bad input, 1 other.
  auto status = [](int python_status) { return python_status == 0 ? 0 : python_status == 2 ? 2 : 1; };
  if (args.overlay) {
    std::vector<std::string> argv = args.dirs;
    for (const std::string& label : args.labels) argv.insert(argv.end(), {"--label", label});
    argv.insert(argv.end(), {"--out", args.out});
    if (!args.formats.empty()) argv.insert(argv.end(), {"--formats", args.formats});
    return status(run_python_module("cotrack.plot.overlay", argv));
  }
  for (const std::string& dir : args.dirs) {
    std::vector<std::string> argv{dir};
    if (!args.formats.empty()) argv.insert(argv.end(), {"--formats", args.formats});
    if (args.no_gif) argv.push_back("--no-gif");
    if (const int s = run_python_module("cotrack.plot", argv); s != 0) return status(s);
  }
  return 0;
}

}  // namespace

Action add_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Draw the figures of run folders (Debian's python3-matplotlib), or E(t) of several on one figure");
  cmd->footer(
      "Each DIR is a folder written by `cotrack run --out DIR`. Without --overlay, each\n"
      "folder's figures (formation, errors, lyapunov, sampling, formation.gif; docs/figures.md)\n"
      "are written into it, as `cotrack run --plot` does. With --overlay, one figure of the\n"
      "max formation error E(t) of every run, each named by its --label (one per DIR, in\n"
      "order; default the folder names), written to STEM.png and STEM.svg.\n"
      "Exit status: 0 ok, 2 a folder missing or not a run folder, a --label count that is\n"
      "not the number of DIRs, or a malformed input file; 1 other failure (e.g. Python's\n"
      "packages missing: the message names them).\n"
      "Examples:\n"
      "  cotrack plot out/paper\n"
      "  cotrack plot out/a out/b --overlay --label 'T0 = 0.04 s' --label 'T0 = 0.5 s' --out out/ab");
  cmd->add_option("DIR", args->dirs, "Run folders written by `cotrack run`")->required();
  cmd->add_flag("--overlay", args->overlay, "One figure of E(t) of every run instead of each run's figures");
  cmd->add_option("--label", args->labels, "With --overlay: the name of a run in the legend, one per DIR in order")
      ->take_all()
      ->allow_extra_args(false);
  cmd->add_option("--out", args->out, "With --overlay: write STEM.png and STEM.svg (default ./overlay)");
  cmd->add_option("--formats", args->formats, "Comma-separated still formats (png, svg, pdf; default png,svg)");
  cmd->add_flag("--no-gif", args->no_gif, "Without --overlay: skip formation.gif (the slowest part)");
  return [args] { return plot(*args); };
}

}  // namespace cotrack::cli
