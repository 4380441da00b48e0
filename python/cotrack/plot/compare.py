r"""The compare figure: the max formation error of each law over time, from ``cotrack compare``.

``cotrack compare SCENARIO --laws ... --out DIR`` writes ``DIR/curves.csv``
(``law,run,t,error,error_mod2pi``; docs/compare.md).  This figure draws, for each law, on a
log scale against time,

* top: $E(t) = \max_i \Vert e_i(t) \Vert$ with headings on $\mathbb{R}$ (the paper's aim), and
* bottom: the same with each heading error wrapped into $[-\pi, \pi]$ (the formation in the
  plane; Kanayama's law tracks headings modulo $2\pi$),

one curve per law for one run; with several runs the median and the 10–90 % band.

``python3 -m cotrack.plot.compare DIR [--formats png,svg]`` writes ``DIR/compare.{png,svg}``.

gids: 'median-<law>', 'band-<law>' (top), 'median2pi-<law>', 'band2pi-<law>' (bottom).
"""

import argparse
import csv
import os
import sys

import numpy as np
from matplotlib.figure import Figure

from cotrack.plot import style
from cotrack.plot.output import save_figure

LAW_COLORS = {
    "sampled": style.OKABE_ITO["blue"],
    "continuous": style.OKABE_ITO["bluish_green"],
    "kanayama": style.OKABE_ITO["vermillion"],
    "naive-hold": style.OKABE_ITO["orange"],
}
LAW_LABELS = {
    "sampled": "sampled law (cont-000)",
    "continuous": "continuous law (cont-00)",
    "kanayama": "Kanayama (leader to all)",
    "naive-hold": "naive hold",
}
FLOOR = 1e-16


def read_curves(path):
    """{law: (t, errors[runs, len(t)], errors_mod2pi[runs, len(t)])}, laws in file order."""
    rows = {}
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = {"law", "run", "t", "error", "error_mod2pi"} - set(reader.fieldnames or [])
        if missing:
            raise ValueError(f"{path}: missing columns {', '.join(sorted(missing))}")
        for r in reader:
            runs = rows.setdefault(r["law"], {})
            runs.setdefault(int(r["run"]), []).append((float(r["t"]), float(r["error"]), float(r["error_mod2pi"])))
    if not rows:
        raise ValueError(f"{path}: no rows")
    out = {}
    for law, runs in rows.items():
        # A diverged run stops early: its curve is padded with NaN to the common grid.
        longest = max(runs.values(), key=len)
        t = np.array([p[0] for p in longest])
        e = np.full((len(runs), len(t)), np.nan)
        e2 = np.full((len(runs), len(t)), np.nan)
        for k, r in enumerate(runs[key] for key in sorted(runs)):
            e[k, :len(r)] = [p[1] for p in r]
            e2[k, :len(r)] = [p[2] for p in r]
        out[law] = (t, e, e2)
    return out


@style.styled
def compare_figure(curves, title=None, figsize=(7.5, 6.5)):
    fig = Figure(figsize=figsize, layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    runs = 1
    for law, (t, e, e2) in curves.items():
        color = LAW_COLORS.get(law, style.NEUTRAL)
        runs = max(runs, e.shape[0])
        for ax, data, tag in ((top, e, ""), (bottom, e2, "2pi")):
            data = np.where(data > FLOOR, data, FLOOR)
            median = np.nanmedian(data, axis=0)
            ax.plot(t, median, color=color, label=LAW_LABELS.get(law, law), gid=f"median{tag}-{law}")
            if data.shape[0] > 1:
                lo, hi = np.nanquantile(data, [0.1, 0.9], axis=0)
                ax.fill_between(t, lo, hi, color=color, alpha=0.18, linewidth=0, gid=f"band{tag}-{law}")
    for ax in (top, bottom):
        ax.set_yscale("log")
        ax.axhline(1e-3, color=style.NEUTRAL, linewidth=0.6, linestyle=(0, (1, 2)))
    top.set_ylabel(r"max error $E(t)$")
    bottom.set_ylabel(r"$E$, headings mod $2\pi$")
    bottom.set_xlabel("t (s)")
    top.legend(loc="center right")
    suffix = f" — median and 10–90 % band over {runs} runs" if runs > 1 else ""
    fig.suptitle(title or f"the paper's law against its rivals{suffix}")
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="python3 -m cotrack.plot.compare",
        description="Max formation error of each law over time, from a `cotrack compare` folder.",
        epilog="example:\n  cotrack compare --out out/compare\n"
               "  PYTHONPATH=python /usr/bin/python3 -m cotrack.plot.compare out/compare",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dir", metavar="DIR", help="folder written by `cotrack compare` (curves.csv)")
    parser.add_argument("--formats", default="png,svg", help="comma-separated: png, svg, pdf (default png,svg)")
    parser.add_argument("--title")
    args = parser.parse_args(argv)
    formats = [f.strip() for f in args.formats.split(",") if f.strip()]
    bad = [f for f in formats if f not in ("png", "svg", "pdf")]
    if bad or not formats:
        print(f"cotrack.plot.compare: error: bad --formats {args.formats}", file=sys.stderr)
        return 2
    try:
        curves = read_curves(os.path.join(args.dir, "curves.csv"))
    except (OSError, ValueError, KeyError) as e:
        print(f"cotrack.plot.compare: error: {e}", file=sys.stderr)
        return 2
    for path in save_figure(compare_figure(curves, args.title), os.path.join(args.dir, "compare"), formats):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
