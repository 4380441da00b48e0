r"""The overlay figure: the max formation error $E(t)$ of several runs on one log axis.

``overlay(runs, labels=None)`` takes run folders, RunData or :class:`cotrack.Run` objects
and returns a Figure with one line per run, labelled (by default each run's folder name or
scenario), and each run's settling threshold (summary.json's ``settling_threshold``; the
fixed 1e-3 of older outputs, said so) as a dotted line — one line when the runs share it.
The legend stands beside the axes.

``python3 -m cotrack.plot.overlay DIR... [--label NAME]... [--out STEM] [--formats png,svg]``
writes STEM.{png,svg} (default ``overlay`` in the current folder) and prints each path;
``cotrack plot DIR... --overlay`` calls it.  Exit status: 0 done; 2 a folder missing or
malformed, or not one --label per DIR (the message says which); 3 missing packages.

gids: 'overlay-<k>' (the k-th run's line, in the order given), 'threshold-<k>' (or
'threshold' when shared).
"""

import argparse
import os
import sys

EXIT_OK, EXIT_FAILURE, EXIT_INPUT, EXIT_DEPENDENCIES = 0, 1, 2, 3
LOG_FLOOR = 1e-16

# line styles in turn, so runs stay apart in print and for colour-blind readers
DASHES = ("-", (0, (5, 2)), (0, (1.5, 1.5)), (0, (6, 2, 1.5, 2)), (0, (3, 1, 1, 1, 1, 1)))


def _label(run):
    if run.directory and run.directory != "<memory>":
        return os.path.basename(os.path.normpath(run.directory)) or run.name
    return run.name


def overlay(runs, labels=None, title=None, figsize=(9.0, 4.8)):
    """E(t) of each run on one figure; ``labels`` one per run (default: folder/scenario)."""
    import numpy as np
    from matplotlib.figure import Figure

    from cotrack.plot import style
    from cotrack.plot.runio import run_data

    runs = [run_data(r, lyapunov=False) if isinstance(r, (str, os.PathLike)) else run_data(r)
            for r in runs]
    if not runs:
        raise ValueError("overlay needs at least one run")
    if labels is None:
        labels = [_label(r) for r in runs]
    labels = list(labels)
    if len(labels) != len(runs):
        raise ValueError(f"{len(labels)} labels for {len(runs)} runs: give one label per run")

    import matplotlib as mpl
    with mpl.rc_context(style.RC):
        fig = Figure(figsize=figsize, layout="constrained")
        ax = fig.add_subplot()
        palette = style.FOLLOWER_COLORS
        for k, (run, label) in enumerate(zip(runs, labels)):
            e = run.max_error
            ax.plot(run.error_times, np.where(e > LOG_FLOOR, e, LOG_FLOOR),
                    color=palette[k % len(palette)], linestyle=DASHES[k % len(DASHES)],
                    linewidth=1.4, label=label, gid=f"overlay-{k}", zorder=3)
        ax.set_yscale("log")
        thresholds = [style.settling_threshold(r.summary) for r in runs]
        if len(set(thresholds)) == 1:
            value, stated = thresholds[0]
            ax.axhline(value, color=style.NEUTRAL, linestyle=":", linewidth=1.1, zorder=2,
                       gid="threshold", label=style.threshold_label(value, stated))
        else:
            for k, ((value, stated), label) in enumerate(zip(thresholds, labels)):
                ax.axhline(value, color=palette[k % len(palette)], linestyle=":", linewidth=1.0,
                           zorder=2, gid=f"threshold-{k}",
                           label=f"{label}: " + style.threshold_label(value, stated))
        ax.set_xlabel("t (s)")
        ax.set_ylabel(r"max formation error $E(t)$")
        ax.set_xlim(min(r.error_times[0] for r in runs), max(r.error_times[-1] for r in runs))
        style.legend_outside(ax)
        style.ensure_log_ticks(ax, "y")
        ax.set_title(title if title is not None else "max formation error of "
                     + (f"{len(runs)} runs" if len(runs) != 1 else "one run"))
    return fig


def build_parser():
    parser = argparse.ArgumentParser(
        prog="python3 -m cotrack.plot.overlay",
        description="E(t) of several run folders on one figure, each labelled.")
    parser.add_argument("dirs", metavar="DIR", nargs="+", help="run folders written by `cotrack run`")
    parser.add_argument("--label", action="append", default=None, metavar="NAME",
                        help="the legend's name of a run: one per DIR, in order (default the folder names)")
    parser.add_argument("--out", default="overlay", metavar="STEM",
                        help="write STEM.png, STEM.svg (default ./overlay)")
    parser.add_argument("--formats", default="png,svg", metavar="LIST",
                        help="comma-separated formats (png, svg, pdf)")
    return parser


def main(argv=None):
    args = build_parser().parse_args(argv)
    from cotrack.plot.cli import use_file_backend
    if args.label is not None and len(args.label) != len(args.dirs):
        print(f"cotrack.plot.overlay: error: {len(args.label)} --label for {len(args.dirs)} "
              "folders: give one --label per DIR, in order", file=sys.stderr)
        return EXIT_INPUT
    formats = [f.strip() for f in args.formats.split(",") if f.strip()]
    bad = [f for f in formats if f not in ("png", "svg", "pdf")]
    if bad or not formats:
        print(f"cotrack.plot.overlay: error: --formats: unknown {', '.join(bad) or 'empty list'}",
              file=sys.stderr)
        return EXIT_INPUT
    for d in args.dirs:
        if not os.path.isdir(d):
            print(f"cotrack.plot.overlay: error: {d}: run folder not found", file=sys.stderr)
            return EXIT_INPUT
    status = use_file_backend("cotrack.plot.overlay")
    if status is not None:
        return status
    from cotrack.plot.output import save_figure
    from cotrack.plot.runio import RunDataError, load_run
    try:
        runs = [load_run(d, lyapunov=False) for d in args.dirs]  # all read before writing
    except RunDataError as exc:
        print(f"cotrack.plot.overlay: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    try:
        for path in save_figure(overlay(runs, labels=args.label), args.out, formats=formats):
            print(path, flush=True)
    except OSError as exc:
        print(f"cotrack.plot.overlay: error: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    return EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
