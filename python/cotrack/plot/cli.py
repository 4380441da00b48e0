"""``python3 -m cotrack.plot DIR`` — render the figures of a cotrack run folder.

Exit status: 0 done; 2 bad usage or a missing/malformed input file (the message names
it); 3 NumPy/Matplotlib/Pillow cannot be imported; 1 anything else (e.g. DIR not
writable).  Every file written is printed on stdout, one per line; notes go to stderr.
"""

import argparse
import os
import sys

from cotrack.plot.deps import INSTALL_HINT, MissingDependencies, check_dependencies

FIGURES = ("formation", "errors", "lyapunov", "sampling", "gif")
FORMATS = ("png", "svg", "pdf")

EXIT_OK, EXIT_FAILURE, EXIT_INPUT, EXIT_DEPENDENCIES = 0, 1, 2, 3

DESCRIPTION = """\
Render the figures of a run folder written by `cotrack run` into that folder:

  formation.{png,svg}  paths in the plane (leader red dotted, followers' centroid cyan
                       solid, as the paper's Fig. 2) and the fleet at six instants
  errors.{png,svg}     e_x, e_y, e_theta of every follower and the max error (log)
  lyapunov.{png,svg}   V0, W1, Omega and the K-exponential envelope (if lyapunov.csv)
  sampling.{png,svg}   final error vs T0 with T*, theta- and empirical limits
                       (if sampling.csv is in DIR or given with --sampling)
  formation.gif        animation of the fleet (<= 15 s, <= 2 MB)

PNGs are 300 dpi.  Needs Debian's python3-matplotlib, python3-numpy, python3-pil."""

EPILOG = """\
example:
  cotrack run --out out/paper
  # optional: a period sweep from `cotrack analyze --sweep-period` (sampling.csv)
  PYTHONPATH=python /usr/bin/python3 -m cotrack.plot out/paper
  PYTHONPATH=python /usr/bin/python3 -m cotrack.plot out/paper --only errors --formats png

exit status: 0 ok, 2 bad arguments or input file (named in the message),
             3 missing Python packages, 1 other failure"""


def _csv_list(choices, what):
    def parse(text):
        items = [item.strip().lower() for item in text.split(",") if item.strip()]
        if not items:
            raise argparse.ArgumentTypeError(f"no {what} given")
        unknown = [item for item in items if item not in choices]
        if unknown:
            raise argparse.ArgumentTypeError(
                f"unknown {what} {', '.join(unknown)} (choose from {', '.join(choices)})")
        return list(dict.fromkeys(items))
    return parse


def build_parser():
    parser = argparse.ArgumentParser(
        prog="python3 -m cotrack.plot", description=DESCRIPTION, epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dir", metavar="DIR", help="run folder written by `cotrack run`")
    parser.add_argument("--formats", type=_csv_list(FORMATS, "format"), default=["png", "svg"],
                        metavar="LIST", help="comma-separated still formats (default png,svg;"
                        " also pdf)")
    parser.add_argument("--only", type=_csv_list(FIGURES, "figure"), metavar="NAMES",
                        help="comma-separated subset of " + ",".join(FIGURES)
                        + "; a named figure whose input is missing is an error")
    parser.add_argument("--no-gif", action="store_true", help="skip formation.gif")
    parser.add_argument("--sampling", metavar="CSV",
                        help="period sweep to plot (default DIR/sampling.csv if present)")
    return parser


def use_file_backend(prog):
    """Checks the figure packages and selects matplotlib's file backend (Agg): None when
    ready, else EXIT_DEPENDENCIES after one line naming what is missing, headed by `prog`."""
    try:
        check_dependencies()
    except MissingDependencies as exc:
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return EXIT_DEPENDENCIES
    import matplotlib
    matplotlib.use("Agg")
    return None


def _note(message):
    print(f"cotrack.plot: {message}", file=sys.stderr)


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    status = use_file_backend("cotrack.plot")
    if status is not None:
        return status
    from cotrack.plot.runio import RunDataError

    try:
        return _render(args)
    except RunDataError as exc:
        print(f"cotrack.plot: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except OSError as exc:
        print(f"cotrack.plot: error: {exc}", file=sys.stderr)
        return EXIT_FAILURE


def _render(args):
    from cotrack.plot.runio import RunDataError, load_run, load_sampling

    wanted = args.only or [f for f in FIGURES if not (f == "gif" and args.no_gif)]
    explicit = set(args.only or [])
    if args.no_gif and "gif" in explicit:
        wanted.remove("gif")
    if args.sampling:
        explicit.add("sampling")
        if "sampling" not in wanted and args.only is None:
            wanted.append("sampling")

    # Read everything first: a bad input file leaves no figures half-made (and the one
    # message printed is the error; notes about skipped figures come after the reading).
    notes = []
    run = load_run(args.dir, lyapunov="lyapunov" in wanted)
    if "lyapunov" in wanted and run.lyapunov is None:
        missing = os.path.join(args.dir, "lyapunov.csv")
        if "lyapunov" in explicit:
            raise RunDataError(missing, "file not found (asked for with --only lyapunov)")
        notes.append(f"no {missing}: skipping the lyapunov figure")
        wanted.remove("lyapunov")
    sweep = None
    if "sampling" in wanted:
        path = args.sampling or os.path.join(args.dir, "sampling.csv")
        if os.path.exists(path) or "sampling" in explicit:
            sweep = load_sampling(path)
        else:
            notes.append(f"no {path}: skipping the sampling figure (see --sampling)")
            wanted.remove("sampling")

    for note in notes:
        _note(note)
    from cotrack.plot.output import save_figure

    def stem(name):
        return os.path.join(args.dir, name)

    for name in wanted:
        if name == "gif":
            from cotrack.plot.animation import write_formation_gif
            paths = [write_formation_gif(run, stem("formation.gif"))]
        else:
            if name == "formation":
                from cotrack.plot.fig_formation import formation_figure
                fig = formation_figure(run)
            elif name == "errors":
                from cotrack.plot.fig_errors import errors_figure
                fig = errors_figure(run)
            elif name == "lyapunov":
                from cotrack.plot.fig_lyapunov import lyapunov_figure
                fig = lyapunov_figure(run)
            else:
                from cotrack.plot.fig_sampling import sampling_figure
                fig = sampling_figure(sweep, run=run)
            paths = save_figure(fig, stem(name), formats=args.formats)
        for path in paths:
            print(path, flush=True)
    return EXIT_OK


__all__ = ["main", "build_parser", "INSTALL_HINT"]
